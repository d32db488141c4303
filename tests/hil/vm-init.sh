#!/bin/busybox sh
# /init of the HIL VM (tests/hil/run.sh builds the initramfs around it).
# Loads the virtio/9p/CAN modules, mounts the host's root read-only over 9p
# at /host (with fresh proc, sys, dev, /tmp, /run) and the writable results
# share at the same path as on the host, then runs tests/hil/hil-tests.sh
# chrooted into the host tree, so the VM runs the host's own binaries,
# libraries and can-utils. Reports the exit status in $RESULTS/rc and as
# the console line "FSA-HIL-RC=<n>", then powers off.
/bin/busybox mkdir -p /proc /sys /dev /host /tmp /usr/bin /usr/sbin /sbin
/bin/busybox --install -s
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
. /hil.conf # ROOT, BUILD, RESULTS, FIXTURES: absolute host paths; CHECKS

die() {
    echo "FSA-HIL: VM setup failed: $*"
    echo "FSA-HIL-RC=90"
    poweroff -f
    sleep 10
}

for m in $(cat /mods/order); do
    insmod "/mods/$m" || die "insmod $m"
done
O=trans=virtio,version=9p2000.L,msize=262144
mount -t 9p -o "$O,ro,cache=loose" host /host || die "mount 9p host root"
mount -t proc proc /host/proc || die "mount proc"
mount -t sysfs sys /host/sys || die "mount sys"
mount -t devtmpfs dev /host/dev || die "mount dev"
mkdir -p /host/dev/pts /host/dev/shm 2>/dev/null
ln -s /proc/self/fd /host/dev/fd 2>/dev/null
ln -s /proc/self/fd/0 /host/dev/stdin 2>/dev/null
ln -s /proc/self/fd/1 /host/dev/stdout 2>/dev/null
ln -s /proc/self/fd/2 /host/dev/stderr 2>/dev/null
mount -t devpts devpts /host/dev/pts
mount -t tmpfs shm /host/dev/shm
mount -t tmpfs tmp /host/tmp || die "mount /tmp"
mount -t tmpfs run /host/run || die "mount /run"
mount -t 9p -o "$O" results "/host$RESULTS" || die "mount 9p results at $RESULTS"
echo "FSA-HIL: VM up after $(cut -d' ' -f1 /proc/uptime) s (kernel $(uname -r))"

chroot /host /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    HOME=/root TMPDIR=/tmp LANG=C.UTF-8 FSA_HIL_MODE=vm FSA_HIL_RESULTS="$RESULTS" FSA_HIL_FIXTURES="$FIXTURES" \
    FSA_HIL_CHECKS="$CHECKS" \
    /bin/bash -c "cd '$ROOT' && exec tests/hil/hil-tests.sh '$BUILD'"
rc=$?
echo "$rc" >"/host$RESULTS/rc"
sync
echo "FSA-HIL: tests done after $(cut -d' ' -f1 /proc/uptime) s"
echo "FSA-HIL-RC=$rc"
poweroff -f
sleep 10
