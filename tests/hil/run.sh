#!/usr/bin/env bash
# Hardware-in-loop harness: run tests/hil/hil-tests.sh against SocketCAN on
# vcan0.
#
#   tests/hil/run.sh BUILD_DIR        (make hil; make test runs it)
#
# If this host can create vcan0 (root, CAN + vcan in its kernel), the tests
# run here. Otherwise (this project's machines: the kernel has no CAN at
# all) a small Linux VM is booted with QEMU (TCG; KVM is not used) from
# Debian's linux-image-amd64 kernel, an initramfs of busybox-static and that
# kernel's virtio/9p/vcan/can-raw modules, and the host's root shared
# read-only over 9p: inside, tests/hil/vm-init.sh chroots into the host tree
# and runs the same hil-tests.sh with the host's binaries and can-utils.
# The exit status comes back through a writable 9p share
# ($BUILD/hil/results/rc), with the console line FSA-HIL-RC=<n> as a second
# channel.
#
# Never skips: anything missing (not root, no kernel, no QEMU, the VM not
# reporting within FSA_HIL_VM_TIMEOUT s, default 300: a run takes 110-155 s,
# of which daemon_drive 25-30 s)
# is a failure.
# FSA_HIL_FORCE_VM=1 uses the VM even when the host has vcan;
# FSA_HIL_CHECKS="NAME ..." runs only those checks (for development: a
# partial run is reported as such and fails).
set -euo pipefail

die() {
    echo "hil: FAIL: $*" >&2
    echo "hil: 0 passed, 1 failed"
    exit 1
}

[ $# -eq 1 ] || die "usage: tests/hil/run.sh BUILD_DIR"
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
[ -d "$1" ] || die "build directory $1 does not exist"
build=$(cd "$1" && pwd)

# The VM mounts fresh /tmp, /run, /dev, /proc and /sys over the host tree,
# hiding a checkout that lives there (a CI clone in /tmp, say): run from a
# copy under /var/tmp instead, and hand the results back.
case "$root/" in
/tmp/* | /run/* | /dev/* | /proc/* | /sys/*)
    if [ -z "${FSA_HIL_RELOCATED:-}" ]; then
        case "$build/" in "$root"/*) ;; *) die "build directory $build is outside the checkout $root" ;; esac
        copy=$(mktemp -d /var/tmp/fsa-hil.XXXXXX)
        echo "hil: $root is hidden inside the VM: running from a copy in $copy"
        (cd "$root" && tar --exclude=./.git -cf - .) | (cd "$copy" && tar -xf -)
        set +e
        FSA_HIL_RELOCATED=1 "$copy/tests/hil/run.sh" "$copy/${build#"$root"/}"
        rc=$?
        rm -rf "$copy"
        exit $rc
    fi ;;
esac
for exe in "$build/fsa-can-monitor" "$build/hil/fsa-cap-sender"; do
    [ -x "$exe" ] || die "$exe not built (make hil builds it)"
done
[ "$(id -u)" -eq 0 ] || die "must run as root (vcan0, ip link, tc; or the VM's 9p root share)"
out="$build/hil"
results="$out/results"
mkdir -p "$results"
rm -f "$results"/*
# The daemon checks' inputs and references (a scene log with a cut pose
# stream, fsa-replay's frames): made here, on the host, since the VM's root
# is read-only and TCG is slow; hil-tests.sh finds them via FSA_HIL_FIXTURES.
fixtures=""
if [ -x "$build/fsa-governor" ]; then
    "$here/fixtures.sh" "$build" "$results" "${FSA_HIL_IF:-vcan0}" || die "tests/hil/fixtures.sh failed"
    fixtures=$results
fi

# ---- on the host, if it has vcan --------------------------------------
host_vcan() {
    [ "${FSA_HIL_FORCE_VM:-0}" = 1 ] && return 1
    modprobe -q vcan 2>/dev/null || true
    modprobe -q can_raw 2>/dev/null || true
    if ip link show vcan0 >/dev/null 2>&1; then
        [ "$(cat /sys/class/net/vcan0/type 2>/dev/null)" = 280 ] || return 1 # ARPHRD_CAN
        return 0
    fi
    ip link add dev vcan0 type vcan 2>/dev/null || return 1
    created_vcan=1
    return 0
}
created_vcan=0
if host_vcan; then
    echo "hil: host kernel $(uname -r) has vcan: running on the host"
    trap '[ $created_vcan = 1 ] && ip link del dev vcan0 2>/dev/null; true' EXIT
    ip link set up vcan0
    set +e
    FSA_HIL_MODE=host FSA_HIL_RESULTS="$results" FSA_HIL_FIXTURES="$fixtures" "$here/hil-tests.sh" "$build"
    rc=$?
    exit $rc
fi

# ---- in a VM -----------------------------------------------------------
echo "hil: host kernel $(uname -r) has no vcan: booting a VM"
qemu=$(command -v qemu-system-x86_64) || die "qemu-system-x86_64 missing (package qemu-system-x86)"
busybox=/bin/busybox
[ -x "$busybox" ] || die "$busybox missing (package busybox-static)"
if readelf -l "$busybox" 2>/dev/null | grep -q 'program interpreter'; then
    die "$busybox is dynamically linked: install busybox-static"
fi
command -v cpio >/dev/null || die "cpio missing"
command -v modprobe >/dev/null || die "modprobe missing (package kmod)"

case "$build/" in
/tmp/* | /run/* | /dev/* | /proc/* | /sys/*)
    die "the VM mounts fresh /tmp, /run, /dev, /proc, /sys: build directory $build is hidden there" ;;
esac

# The newest Debian kernel with both an image and its modules.
kver=""
for d in $(ls -1 /lib/modules 2>/dev/null | sort -V -r); do
    if [ -r "/boot/vmlinuz-$d" ] && [ -d "/lib/modules/$d/kernel/net/can" ]; then
        kver=$d
        break
    fi
done
[ -n "$kver" ] || die "no /boot/vmlinuz-<v> with CAN modules in /lib/modules/<v> (package linux-image-amd64)"
kernel="/boot/vmlinuz-$kver"

# initramfs: busybox, the modules in dependency order, /init, /hil.conf.
ird="$out/initramfs"
rm -rf "$ird"
mkdir -p "$ird/bin" "$ird/mods"
cp "$busybox" "$ird/bin/busybox"
: >"$ird/mods/order"
mods="virtio_pci 9pnet_virtio 9p vcan can_raw sch_plug"
: >"$out/modules.deps"
for m in $mods; do
    modprobe -S "$kver" --show-depends "$m" >>"$out/modules.deps" ||
        die "modprobe -S $kver --show-depends $m failed"
done
awk '$1 == "insmod" && !seen[$2]++ { print $2 }' "$out/modules.deps" >"$out/modules.list"
while read -r f; do
    b=$(basename "$f")
    case "$b" in
    *.ko) cp "$f" "$ird/mods/$b" ;;
    *.ko.xz) b=${b%.xz}; xz -dc "$f" >"$ird/mods/$b" ;;
    *.ko.zst) b=${b%.zst}; zstd -qdc "$f" >"$ird/mods/$b" ;;
    *.ko.gz) b=${b%.gz}; gzip -dc "$f" >"$ird/mods/$b" ;;
    *) die "unexpected module file $f" ;;
    esac
    echo "$b" >>"$ird/mods/order"
done <"$out/modules.list"
cp "$here/vm-init.sh" "$ird/init"
chmod 755 "$ird/init"
printf "ROOT='%s'\nBUILD='%s'\nRESULTS='%s'\nFIXTURES='%s'\nCHECKS='%s'\n" "$root" "$build" "$results" "$fixtures" \
    "${FSA_HIL_CHECKS:-}" >"$ird/hil.conf"
(cd "$ird" && find . | cpio -o -H newc --quiet | gzip -1) >"$out/initramfs.cpio.gz"

timeout_s=${FSA_HIL_VM_TIMEOUT:-300}
console="$out/console.log"
echo "hil: kernel $kernel, $(wc -l <"$ird/mods/order") modules, TCG, timeout ${timeout_s} s"
echo "hil: ---- VM console ----"
t0=$(date +%s.%N)
set +e
# -smp 2: multi-threaded TCG, so sender, monitor and candump run concurrently.
# nice -n -10: the VM's timing checks (20 ms frames, a 60 ms timeout) should
# not see the host's other work (parallel builds) as stalls of the VM.
timeout -k 5 "$timeout_s" nice -n -10 "$qemu" -accel tcg -smp 2 -m 512 -nodefaults -no-user-config \
    -display none -serial stdio -net none -no-reboot \
    -kernel "$kernel" -initrd "$out/initramfs.cpio.gz" \
    -append "console=ttyS0 quiet panic=-1" \
    -virtfs local,path=/,mount_tag=host,security_model=none,readonly=on,multidevs=remap \
    -virtfs "local,path=$results,mount_tag=results,security_model=none" \
    </dev/null 2>&1 | tr -d '\r' | tee "$console"
qrc=${PIPESTATUS[0]}
set -e
t1=$(date +%s.%N)
echo "hil: ---- end of VM console ----"
echo "hil: VM ran $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s (qemu exit $qrc)"
[ "$qrc" -ne 124 ] && [ "$qrc" -ne 137 ] || die "VM timed out after ${timeout_s} s"
rc=""
if [ -s "$results/rc" ]; then
    rc=$(tr -dc '0-9' <"$results/rc")
fi
if [ -z "$rc" ]; then
    rc=$(sed -n 's/^FSA-HIL-RC=\([0-9]*\)$/\1/p' "$console" | tail -1)
fi
[ -n "$rc" ] || die "the VM reported no result (see $console)"
counts=$(grep -E '^hil: [0-9]+ passed, [0-9]+ failed$' "$console" | tail -1 || true)
if [ "$rc" -ne 0 ]; then
    echo "hil: FAIL: hil-tests.sh exited $rc in the VM"
    echo "${counts:-hil: 0 passed, 1 failed}"
    exit 1
fi
[ -n "$counts" ] || die "hil-tests.sh passed but printed no counts"
echo "hil: VM tests passed"
echo "$counts"
