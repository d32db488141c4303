#!/usr/bin/env bash
# Hardware-in-loop checks of the SocketCAN cap frame on vcan0, as root, on a
# host with vcan or inside the VM of tests/hil/run.sh (which calls this).
#
#   tests/hil/hil-tests.sh BUILD_DIR
#
# Checks (each prints its evidence: candump excerpt, monitor summary,
# sender counters):
#   clean_bus     fsa-cap-sender at 20 ms -> fsa-can-monitor: no violation,
#                 period jitter measured; candump -L shows exactly the frames
#                 the sender's fsa_candump log says it sent; the monitor
#                 reads candump's own log (--log) without a violation
#   canplayer     can-utils' canplayer replays the sender's fsa_candump log
#                 onto the bus: the monitor decodes the same caps
#   inject        frames injected with cansend: a corrupted one (CRC), a
#                 repeated and a skipped counter, DLC 2, a 1 s gap (timeout),
#                 and a wrong data ID: each caught and counted
#   link_bounce   ip link set vcan0 down / up while sending: the port counts
#                 the down state and its re-open attempts, resumes sending;
#                 the monitor sees frames again, counters continuous
#   link_recreate ip link del / add vcan0 (new ifindex): the same
#   tx_full       a transmit queue that cannot drain (plug qdisc): ENOBUFS
#                 counted as tx_full, frames dropped, never blocking; after
#                 release the monitor sees continuous counters
#   rx_filter     the monitor started 10 times on ID 0x3A0 while a sender
#                 floods the bus with 0x3A1: none receives a frame (the
#                 socket's filter is set before bind)
#   daemon_*      when BUILD_DIR/fsa-governor exists (run_daemon_checks;
#                 inputs from tests/hil/fixtures.sh), fsa-governor driven by
#                 LCM logs (file://, speed=1) onto the bus, with a witness
#                 sender on ID 0x3A1 to tell whole-VM stalls apart:
#     daemon_replay       the recorded drive: every frame on the bus valid,
#                         continuous, in time (monitor, candump -L), the
#                         daemon's own frames, and fsa-replay's (aligned)
#     daemon_jitter       the frame period of that run within its bounds
#     daemon_pose_cut     poses cut at 10 s: cap 0 + STOP + STALE_POSE
#                         within pose_max_age + a period (+ allowance)
#     daemon_link_bounce  ip link down 1 s / up during a run: the daemon
#                         lives on (exit 0), reports the outage (stderr,
#                         port counters), frames resume, only the
#                         outage's frames missing
#     daemon_inject       cansend injects corrupted frames (CRC, DLC)
#                         into a daemon run: the stand-in catches each
#     daemon_ext_id       [can] id = 0x18FEF1A0: 29-bit extended frames on
#                         the bus (candump), each valid for the stand-in on
#                         that ID; one on the standard 0x1A0 receives none
#     daemon_drive        the closed loop (fsa-drive --daemon, issue 16) on
#                         the bundled drive's terrain and path, its first
#                         3 s: poses and tiles over LCM (udpm on loopback),
#                         the cap frames back over vcan0: every tick's frame
#                         received and equal to the daemon's own log, seen
#                         by candump -L, no message lost, no timeout; the
#                         per-tick CSV is the host's run over the daemon's
#                         candump FIFO (fixtures.sh), byte for byte
# The last line is "hil: N passed, N failed"; exit 0 only if none failed.
set -uo pipefail
export LC_ALL=C # "." in $EPOCHREALTIME and in the tools' numbers

B=${1:?usage: hil-tests.sh BUILD_DIR}
B=$(cd "$B" && pwd)
IF=${FSA_HIL_IF:-vcan0}
ID=3A0
MON=$B/fsa-can-monitor
SND=$B/hil/fsa-cap-sender
T=$(mktemp -d "${TMPDIR:-/tmp}/fsa-hil.XXXXXX")
RES=${FSA_HIL_RESULTS:-$T}
PERIOD_MS=20

pass=0
fail=0
failed=()
cur_ok=1
bg_pids=()

cleanup() {
    local p
    for p in "${bg_pids[@]}"; do
        kill "$p" 2>/dev/null
    done
    tc qdisc del dev "$IF" root 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT

log() { echo "  $*"; }
bad() {
    echo "  FAIL: $*"
    cur_ok=0
}
# Few processes: under TCG every fork+exec over 9p costs 0.1-0.5 s (more
# while a daemon runs on the other vCPU), so the helpers below, and every
# poll loop, use bash builtins only.
now() { echo "$EPOCHREALTIME"; }
# to_micro X: decimal X (e.g. -12.5, 1797299784.685809) as an integer in
# millionths, in REPLY; fails if X is not a plain decimal.
to_micro() {
    local f
    [[ $1 =~ ^(-?)([0-9]*)(\.([0-9]*))?$ ]] || return 1
    [ -n "${BASH_REMATCH[2]}${BASH_REMATCH[4]}" ] || return 1
    f=${BASH_REMATCH[4]}000000
    REPLY=$((10#${BASH_REMATCH[2]:-0} * 1000000 + 10#${f:0:6}))
    [ -z "${BASH_REMATCH[1]}" ] || REPLY=$((-REPLY))
}
# fmt_micro N DIGITS: N millionths as a decimal with DIGITS (1..6) digits
# (truncated), in REPLY.
fmt_micro() {
    local n=$1 s="" f
    [ "$n" -ge 0 ] || { s=-; n=$((-n)); }
    printf -v f '%06d' $((n % 1000000))
    REPLY=$s$((n / 1000000)).${f:0:$2}
}
# ms_between T0 T1: T1 - T0 (epoch seconds) in ms with 1 digit, in stdout.
ms_between() {
    local a
    to_micro "$1" && a=$REPLY && to_micro "$2" || { echo ""; return; }
    fmt_micro $(((REPLY - a) * 1000)) 1
    echo "$REPLY"
}
elapsed() {
    local a
    to_micro "$1"
    a=$REPLY
    to_micro "$EPOCHREALTIME"
    fmt_micro $((REPLY - a)) 2
    echo "$REPLY"
}
# nap S: sleep S seconds without a process (read -t on a FIFO nobody writes).
mkfifo "$T/nap"
exec {NAPFD}<>"$T/nap"
nap() { read -r -t "$1" -u "$NAPFD" _; return 0; }
# has FILE TEXT: FILE has a line containing TEXT.
has() {
    local l
    [ -f "$1" ] || return 1
    while IFS= read -r l || [ -n "$l" ]; do
        [[ $l == *"$2"* ]] && return 0
    done <"$1"
    return 1
}
# indent FILE [SKIP_PREFIX]: FILE's lines, indented (those starting with
# SKIP_PREFIX left out).
indent() {
    local l
    [ -f "$1" ] || return 0
    while IFS= read -r l || [ -n "$l" ]; do
        [ -n "${2:-}" ] && [[ $l == "$2"* ]] && continue
        printf '    %s\n' "$l"
    done <"$1"
}

# load FILE PREFIX ARRAY: the key=value pairs of the last "PREFIX: ..." line
# of FILE (the monitor's "summary:", the sender's "sender:") into ARRAY
# (values cut at "(": last_errno=105(No buffer ...) -> 105).
declare -A M S
load() {
    local -n arr=$3
    local l line="" w
    arr=()
    if [ -f "$1" ]; then
        while IFS= read -r l; do
            [[ $l == "$2: "* ]] && line=$l
        done <"$1"
    fi
    for w in ${line#*: }; do
        [[ $w == *=* ]] && arr[${w%%=*}]=${w#*=}
    done
    for w in "${!arr[@]}"; do
        arr[$w]=${arr[$w]%%(*}
    done
}
mon() { load "$T/$1.mon" summary M; }
snd() { load "$T/$1.snd" sender S; }
# gov NAME: the daemon's CAN port counters at exit ("fsa-governor: CAN IF: sent=...").
declare -A G
gov() { load "$T/$1.gov" "fsa-governor: CAN $IF" G; }

# expect DESC ACTUAL OP EXPECTED   (numeric; OP one of == != < <= > >=)
expect() {
    local desc=$1 a=$2 op=$3 e=$4 ok a6
    if [ -z "$a" ]; then
        bad "$desc: no value (expected $op $e)"
        return
    fi
    if [[ $a =~ ^-?[0-9]+$ && $e =~ ^-?[0-9]+$ ]]; then
        ok=$((a $op e))
    elif to_micro "$a" && a6=$REPLY && to_micro "$e"; then
        ok=$((a6 $op REPLY))
    else
        ok=$(awk -v a="$a" -v e="$e" "BEGIN { print (a $op e) ? 1 : 0 }")
    fi
    if [ "$ok" = 1 ]; then
        log "ok: $desc = $a ($op $e)"
    else
        bad "$desc = $a, expected $op $e"
    fi
}

# expect_rt DESC ACTUAL OP EXPECTED: a real-time bound (a period, a gap
# beyond the controller's timeout). Asserted for the rel build, the one
# that is deployed. The ASan build runs ~3x slower under TCG (its first
# full look-ahead tick alone takes 70-100 ms) and on a shared host its
# timing is the emulator's and the host's, not the daemon's (a clean-clone
# run read a 101 ms first tick, p99 47 ms; the one before passed): there
# the figure is reported, not asserted; every functional check of the
# ASan run (frames, payloads, CRCs, counters, E2E states, byte equality
# with fsa-replay) is asserted as in the rel run.
expect_rt() {
    if [ "$BUILD_KIND" = ASan ]; then
        log "reported (ASan: no real-time build): $1 = ${2:-none} (its bound: $3 $4)"
    else
        expect "$@"
    fi
}

# wait_until TIMEOUT_S CMD...: poll every 0.1 s until CMD succeeds, for at
# most TIMEOUT_S seconds (an integer).
wait_until() {
    local end=$((${EPOCHREALTIME//[!0-9]/} + $1 * 1000000))
    shift
    while ! "$@"; do
        [ "${EPOCHREALTIME//[!0-9]/}" -lt $end ] || return 1
        nap 0.1
    done
    return 0
}

# Start a monitor in the background: start_monitor NAME ARGS...; waits until
# it listens. Output in $T/NAME.mon (stdout + stderr), CSV in $T/NAME.csv.
start_monitor() {
    local name=$1
    shift
    "$MON" -i "$IF" --period-ms "$PERIOD_MS" --out "$T/$name.csv" "$@" >"$T/$name.mon" 2>&1 &
    mon_pid=$!
    bg_pids+=("$mon_pid")
    wait_until 20 has "$T/$name.mon" "listening" || bad "monitor $name did not start listening"
}

# Wait for a background process, give its exit status.
finish() {
    local rc
    wait "$1"
    rc=$?
    return $rc
}

# count_rows CSV T: rows of a monitor CSV with status ok after time T (epoch
# seconds, the CSV's format; 0 = all), in ROWS; complete lines only.
count_rows() {
    local -a L
    local l n=0
    ROWS=0
    [ -f "$1" ] || return 0
    mapfile -t -s 1 L <"$1"
    for l in "${L[@]}"; do
        [[ $l == *,ok && ( $2 == 0 || ${l%%,*} > $2 ) ]] && n=$((n + 1))
    done
    ROWS=$n
}
rows_after() { count_rows "$1" "$2"; echo $ROWS; }
rows_ge() { count_rows "$1" "$2"; [ $ROWS -ge "$3" ]; }
# Rows of a monitor CSV, any status.
all_rows_ge() {
    local -a L
    [ -f "$1" ] || return 1
    mapfile -t -s 1 L <"$1"
    [ ${#L[@]} -ge "$2" ]
}

show_monitor() { # NAME
    log "monitor ($1):"
    indent "$T/$1.mon" "summary:"
    cp "$T/$1.mon" "$RES/$1.mon" 2>/dev/null
    [ -f "$T/$1.csv" ] && cp "$T/$1.csv" "$RES/$1.csv" 2>/dev/null
}

reset_bus() {
    tc qdisc del dev "$IF" root 2>/dev/null
    if ! ip link show "$IF" >/dev/null 2>&1; then
        ip link add dev "$IF" type vcan || return 1
    fi
    ip link set "$IF" txqueuelen 1000 2>/dev/null
    ip link set up "$IF"
}

ONLY=${FSA_HIL_CHECKS:-}
skipped=0
check() { # NAME: runs t_NAME (unless FSA_HIL_CHECKS leaves it out)
    local name=$1 t0
    if [ -n "$ONLY" ] && [[ " $ONLY " != *" $name "* ]]; then
        skipped=$((skipped + 1))
        return
    fi
    echo "== hil: $name"
    cur_ok=1
    t0=$(now)
    if ! reset_bus; then
        bad "cannot set up $IF"
    else
        "t_$name"
    fi
    if [ $cur_ok = 1 ]; then
        pass=$((pass + 1))
        echo "== hil: $name: ok ($(elapsed "$t0") s)"
    else
        fail=$((fail + 1))
        failed+=("$name")
        echo "== hil: $name: FAILED ($(elapsed "$t0") s)"
    fi
}

# ---- checks -------------------------------------------------------------

t_clean_bus() {
    local n=150 rc cdp k
    candump -L "$IF" >"$T/candump.log" 2>"$T/candump.err" &
    cdp=$!
    bg_pids+=("$cdp")
    # candump prints nothing until a frame: probe with another ID until seen
    wait_until 20 probe_candump || bad "candump did not start"
    start_monitor clean --frames $n --duration-s 60
    "$SND" --iface "$IF" --frames $n --period-ms $PERIOD_MS --log "$T/sent.log" >"$T/clean.snd" 2>&1
    log "$(<"$T/clean.snd")"
    finish "$mon_pid"
    rc=$?
    sleep 0.2
    kill -INT "$cdp" 2>/dev/null
    wait "$cdp" 2>/dev/null
    show_monitor clean
    mon clean
    snd clean
    expect "monitor exit status" "$rc" == 0
    expect "monitor frames" "${M[frames]:-}" == $n
    expect "monitor violations" "${M[violations]:-}" == 0
    expect "sender sent" "${S[sent]:-}" == $n
    expect "sender tx_full + tx_errors + dropped_down" \
        "$((${S[tx_full]:-1} + ${S[tx_errors]:-1} + ${S[dropped_down]:-1}))" == 0
    expect "mean period (ms)" "${M[period_mean_ms]:-}" "<" 21
    expect "mean period (ms)" "${M[period_mean_ms]:-}" ">" 19
    log "live period (ms, $PERIOD_MS nominal): min ${M[period_min_ms]:-} max ${M[period_max_ms]:-}" \
        "mean ${M[period_mean_ms]:-} std ${M[period_std_ms]:-} p99 ${M[period_p99_ms]:-}" \
        "jitter max ${M[jitter_max_ms]:-}"
    grep " $ID#" "$T/candump.log" >"$T/candump.cap"
    cp "$T/candump.cap" "$RES/candump.log" 2>/dev/null
    mapfile -t k <"$T/candump.cap"
    log "candump -L $IF excerpt (${#k[@]} frames with ID $ID):"
    printf '    %s\n' "${k[@]:0:5}" "..." "${k[@]: -2}"
    expect "candump frames with ID $ID" "${#k[@]}" == $n
    cut -d' ' -f2- "$T/candump.cap" >"$T/a.txt"
    cut -d' ' -f2- "$T/sent.log" >"$T/b.txt"
    if cmp -s "$T/a.txt" "$T/b.txt"; then
        log "ok: candump's frames = the sender's fsa_candump_format log, line for line"
    else
        bad "candump's frames differ from the sender's log"
        diff "$T/a.txt" "$T/b.txt" | head -5
    fi
    # The monitor on candump's own log (kernel receive timestamps).
    "$MON" --log "$T/candump.log" --period-ms $PERIOD_MS --summary-only >"$T/clean_log.mon" 2>&1
    rc=$?
    mon clean_log
    log "monitor --log on candump's log: ${M[frames]:-} frames, ${M[violations]:-} violations"
    expect "monitor --log exit status" "$rc" == 0
    expect "monitor --log frames" "${M[frames]:-}" == $n
    grep '^summary:' "$T/clean.mon" >"$RES/jitter.txt" 2>/dev/null
}

probe_candump() {
    cansend "$IF" 7FF#01 && sleep 0.1 && grep -q ' 7FF#01' "$T/candump.log"
}

t_canplayer() {
    local rc n=50
    if [ ! -s "$T/sent.log" ]; then
        bad "no sender log from clean_bus"
        return
    fi
    head -$n "$T/sent.log" >"$T/play.log"
    start_monitor play --frames $n --duration-s 60
    canplayer -I "$T/play.log" 2>&1 | sed 's/^/    canplayer: /'
    finish "$mon_pid"
    rc=$?
    show_monitor play
    mon play
    expect "monitor exit status" "$rc" == 0
    expect "monitor frames" "${M[frames]:-}" == $n
    tail -n +2 "$T/play.csv" | cut -d, -f2- >"$T/a.txt"
    tail -n +2 "$T/clean.csv" | head -$n | cut -d, -f2- >"$T/b.txt"
    if cmp -s "$T/a.txt" "$T/b.txt"; then
        log "ok: canplayer's replay of the fsa_candump log decodes to the same counters and caps"
    else
        bad "replayed caps differ from the live ones"
    fi
}

t_inject() {
    local f rc rc2 bad2 d x pid_inject
    "$SND" --emit 8 --id 0x$ID >"$T/emit.txt"
    mapfile -t f <"$T/emit.txt"
    if [ ${#f[@]} -ne 8 ]; then
        bad "fsa-cap-sender --emit 8 gave ${#f[@]} frames"
        return
    fi
    # frame 2 with bit 4 of byte 3 flipped
    d=${f[2]#*#}
    bad2="$ID#${d:0:6}$(printf '%02X' $((0x${d:6:2} ^ 0x10)))${d:8}"
    log "valid frames 0..7: ${f[*]}"
    log "corrupted frame 2: $bad2"
    start_monitor inject --frames 10 --duration-s 60 --timeout-ms 700
    pid_inject=$mon_pid
    start_monitor inject_did --frames 10 --duration-s 60 --timeout-ms 700 --data-id 0x0FA4
    local seq=("${f[0]}" "${f[1]}" "$bad2" "${f[2]}" "${f[3]}" "${f[3]}" "${f[5]}" "$ID#0011" "${f[6]}")
    log "cansend: ${seq[*]}, (1 s) ${f[7]}"
    for x in "${seq[@]}"; do
        cansend "$IF" "$x" || bad "cansend $x"
    done
    sleep 1.0 # > --timeout-ms: one timeout
    cansend "$IF" "${f[7]}" || bad "cansend ${f[7]}"
    finish "$mon_pid"
    rc2=$?
    finish "$pid_inject"
    rc=$?
    show_monitor inject
    mon inject
    expect "monitor exit status (violations)" "$rc" == 3
    expect "frames" "${M[frames]:-}" == 10
    expect "valid" "${M[valid]:-}" == 8
    expect "crc_errors" "${M[crc_errors]:-}" == 1
    expect "repeats" "${M[repeats]:-}" == 1
    expect "jumps" "${M[jumps]:-}" == 1
    expect "lost" "${M[lost]:-}" == 1
    expect "dlc_errors" "${M[dlc_errors]:-}" == 1
    expect "timeouts" "${M[timeouts]:-}" == 1
    log "the same frames with a wrong data ID (0x0FA4):"
    grep "^summary:" "$T/inject_did.mon" | sed 's/^/    /'
    mon inject_did
    expect "wrong data ID: exit status" "$rc2" == 3
    expect "wrong data ID: crc_errors" "${M[crc_errors]:-}" == 9
    expect "wrong data ID: valid" "${M[valid]:-}" == 0
}

# Send, break the link with DOWN_CMD, restore it with UP_CMD, and check the
# port went down, re-opened and resumed, and the monitor saw it resume.
link_cycle() { # NAME "DOWN_CMD" "UP_CMD"
    local name=$1 down_cmd=$2 up_cmd=$3 snd_pid t_down t_up rc
    start_monitor "$name" --duration-s 60 --timeout-ms 100
    "$SND" --iface "$IF" --duration-s 60 --period-ms $PERIOD_MS --retry-ms 200 >"$T/$name.snd" 2>&1 &
    snd_pid=$!
    bg_pids+=("$snd_pid")
    wait_until 20 rows_ge "$T/$name.csv" 0 25 || bad "no frames before the link change"
    t_down=$(now)
    eval "$down_cmd" || bad "$down_cmd failed"
    sleep 0.5
    eval "$up_cmd" || bad "$up_cmd failed"
    t_up=$(now)
    log "link down at $t_down, up again at $t_up ($down_cmd; sleep 0.5; $up_cmd)"
    wait_until 30 rows_ge "$T/$name.csv" "$t_up" 50 || bad "fewer than 50 frames after the link came back"
    kill -TERM "$mon_pid"
    finish "$mon_pid"
    rc=$?
    kill -TERM "$snd_pid"
    wait "$snd_pid"
    log "$(<"$T/$name.snd")"
    show_monitor "$name"
    mon "$name"
    snd "$name"
    expect "monitor exit status (the gap is a timeout)" "$rc" == 3
    expect "frames after the link came back" "$(rows_after "$T/$name.csv" "$t_up")" ">=" 50
    expect "crc_errors" "${M[crc_errors]:-}" == 0
    # The counter advances only for frames the kernel accepted, so the
    # outage itself leaves no gap; but a frame accepted in the instant the
    # interface goes down (or comes up) can still be lost in the kernel:
    # at most one jump of at most 2 frames, never a repeat.
    expect "counter repeats" "${M[repeats]:-}" == 0
    expect "counter jumps (frames lost in the kernel at the transition)" "${M[jumps]:-}" "<=" 1
    expect "frames missing by the counter" "${M[lost]:-}" "<=" 2
    expect "timeouts" "${M[timeouts]:-}" ">=" 1
    expect "sender down_events" "${S[down_events]:-}" ">=" 1
    expect "sender reopen_attempts" "${S[reopen_attempts]:-}" ">=" 1
    expect "sender reopens" "${S[reopens]:-}" ">=" 1
    expect "sender down at the end" "${S[down]:-}" == 0
    expect "sender dropped_down" "${S[dropped_down]:-}" ">=" 1
    expect "sender tx_errors" "${S[tx_errors]:-}" == 0
    # re-open throttle: at most one attempt per 200 ms of the outage
    expect "reopen_attempts vs outage ${M[period_max_ms]:-} ms / 200 ms + 2" "${S[reopen_attempts]:-}" "<=" \
        "$(awk -v g="${M[period_max_ms]:-0}" 'BEGIN { print int(g / 200) + 2 }')"
    log "longest send() call: ${S[max_send_call_us]:-} us"
}

t_link_bounce() {
    link_cycle bounce "ip link set $IF down" "ip link set $IF up"
}

t_link_recreate() {
    link_cycle recreate "ip link del dev $IF" "ip link add dev $IF type vcan && ip link set up $IF"
}

t_tx_full() {
    local rc sent t0 ms
    # 1. txqueuelen 1 alone: vcan has no queueing discipline (noqueue), so
    #    its transmit never backs up; recorded, not required.
    ip link set "$IF" txqueuelen 1
    log "qdisc: $(tc qdisc show dev "$IF")"
    "$SND" --iface "$IF" --burst 2000 >"$T/q1.snd" 2>&1
    log "txqueuelen 1, burst of 2000: $(<"$T/q1.snd")"
    snd q1
    expect "burst: sent + tx_full" "$((${S[sent]:-0} + ${S[tx_full]:-0}))" == 2000
    expect "burst: tx_errors" "${S[tx_errors]:-}" == 0
    ip link set "$IF" txqueuelen 1000
    # 2. A queue that cannot drain: a plug qdisc (64 bytes = 4 frames) holds
    #    every frame, like a controller that stopped acknowledging.
    start_monitor txfull --duration-s 60 --timeout-ms 100000
    tc qdisc add dev "$IF" root plug limit 64 || bad "tc qdisc add plug failed"
    log "qdisc: $(tc qdisc show dev "$IF")"
    t0=$(now)
    timeout 30 "$SND" --iface "$IF" --burst 200 >"$T/txfull.snd" 2>&1
    rc=$?
    ms=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.0f", (b - a) * 1000 }')
    log "plugged queue, burst of 200 (${ms} ms incl. start-up): $(<"$T/txfull.snd")"
    snd txfull
    sent=${S[sent]:-0}
    expect "sender exit status (did not block)" "$rc" == 0
    expect "sent into the plugged queue" "$sent" "<=" 4
    expect "tx_full (ENOBUFS)" "${S[tx_full]:-}" == $((200 - sent))
    expect "last_errno (ENOBUFS = 105)" "${S[last_errno]:-}" == 105
    expect "tx_errors" "${S[tx_errors]:-}" == 0
    expect "down" "${S[down]:-}" == 0
    expect "longest send() call (us)" "${S[max_send_call_us]:-}" "<" 50000
    # Release, then a normal burst. vcan has no IFF_ECHO: the CAN core
    # loops each accepted frame back to local sockets before the qdisc, so
    # the monitor sees exactly the frames the kernel accepted (none of the
    # refused ones), the 4 held ones at once.
    tc qdisc change dev "$IF" root plug release_indefinite || bad "plug release failed"
    "$SND" --iface "$IF" --burst 20 >"$T/txfull2.snd" 2>&1
    log "released, burst of 20: $(<"$T/txfull2.snd")"
    snd txfull2
    expect "sent after release" "${S[sent]:-}" == 20
    wait_until 20 all_rows_ge "$T/txfull.csv" $((sent + 20)) || bad "monitor did not see $((sent + 20)) frames"
    kill -TERM "$mon_pid"
    finish "$mon_pid"
    tc qdisc del dev "$IF" root
    show_monitor txfull
    mon txfull
    expect "monitor frames (= accepted)" "${M[frames]:-}" == $((sent + 20))
    expect "monitor crc_errors" "${M[crc_errors]:-}" == 0
    # Two sender processes, each starting at counter 0: one jump where the
    # second starts, nothing else.
    expect "monitor counter errors" "${M[counter_errors]:-}" "<=" 1
}

# ---- daemon checks -------------------------------------------------------
# fsa-governor on $IF, fed LCM logs through LCM's file:// provider at
# speed=1. The daemon runs on the log clock: each message's own utime
# drives its ticks (as in fsa-replay), so its frames follow the log's
# pacing and carry fsa-replay's values for the same log, as long as the
# daemon keeps real time. The references (fsa-replay's frames, decoded by
# the monitor's --log mode) and the cut scene log come from
# tests/hil/fixtures.sh: made on the host by run.sh before the VM boots
# (FSA_HIL_FIXTURES), else here in $T.
#
# What is compared, frame by frame, for each daemon run:
#   bus = daemon  the frames on $IF (candump -L, the monitor's CSV) are the
#                 frames the daemon says it sent (its own --candump log):
#                 same count, same payload bytes 0-7 (one encoding, one
#                 alive counter: fsa_loop_deliver), in order. Exact; in (d)
#                 the daemon's log has no frame of the outage either (a
#                 dropped frame is neither sent nor logged), and at most 2
#                 frames the kernel accepted at the transition may be
#                 missing on the bus.
#   bus ~ replay  the monitor's decoded frames (cap, sdd_min, sdd_max,
#                 flags, reason) against fsa-replay's, aligned by
#                 tests/hil/align.awk: equal, in order, except around a
#                 stall (a period > STALL_MS on the bus, or a burst: one <
#                 half a period), where a late
#                 real-time loop may skip ticks (fsa_loop_tick: "late:
#                 skip, never burst") or send a stale verdict (a tick run
#                 before messages that arrived late: the previous frame's
#                 values or an earlier replay frame's, nothing else). Each
#                 such frame is listed; at most EXCUSE_PCT % of the frames.
#                 Without a stall (the rel build so far) it is exact, and
#                 the daemon's --candump log is fsa-replay's byte for byte.
#
# A witness: during every daemon run fsa-cap-sender sends its own 20 ms
# frames on ID $WITNESS_ID, and candump -L records both. A gap in the
# daemon's frames that the witness's frames show too (the witness silent for
# all but 2 periods of it) is a stall of the whole VM (TCG, or the host's
# other work): it is reported, and left out of the timeout and jitter
# assertions; any other gap counts.
#
# Bounds, on the kernel receive timestamps; the ASan build
# (build/san, detected by its __asan_init) runs ~3x slower under TCG, its
# first full look-ahead tick alone takes 70-80 ms, so it gets its own:
#                      rel    ASan
#   DTIMEOUT_MS         60     100  the controller's timeout: 3 periods
#                                   (the monitor's default); 5 for ASan
#   JITTER_MS           40      80  max |period - 20 ms| over the drive
#                                   (whole-VM stalls left out): every
#                                   period <= the controller's timeout.
#                                   (It was 35, 5 ms inside the timeout:
#                                   a margin of no contract's, which TCG's
#                                   scheduling on a shared 2-core host
#                                   broke in 1 of 8 recorded rel runs,
#                                   35.49 ms, one late tick the witness
#                                   did not share; the other seven read
#                                   8 - 30 ms. The distribution is held by
#                                   P99_MS and STD_MS.)
#   P99_MS              35      40  99th percentile period (the same set)
#   STD_MS               6       8  standard deviation of the period
#   MEAN_TOL_MS        0.5     0.5  |mean period - 20 ms|: the log's
#                                   pacing is kept, no drift
#   STOP_ALLOW_MS       60      60  pose cut: allowance over pose_max_age +
#                                   one period; 20 ms of it because on the
#                                   log clock a paused stream's ticks run
#                                   off the daemon's timer one period late
#                                   (by design: the timer fires once the
#                                   stream has paused a whole period), 40 ms
#                                   of scheduling under TCG
#   STALL_MS            30      30  1.5 periods: opens an alignment window
GOV=$B/fsa-governor
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
CFG=$ROOT/data/governor.ini
DRIVE=$ROOT/data/hill-crater/drive.lcmlog
ALIGN=$ROOT/tests/hil/align.awk
FIX=${FSA_HIL_FIXTURES:-}
STALL_MS=30
EXCUSE_PCT=10
MEAN_TOL_MS=0.5
STOP_ALLOW_MS=60
STOP_IDLE_MS=1500 # the monitor ends a run 1.5 s after the daemon's last frame
WITNESS_ID=3A1
set_bounds() {
    if grep -qa __asan_init "$GOV"; then
        BUILD_KIND=ASan
        DTIMEOUT_MS=100 JITTER_MS=80 P99_MS=40 STD_MS=8
    else
        BUILD_KIND=rel
        DTIMEOUT_MS=60 JITTER_MS=40 P99_MS=35 STD_MS=6
    fi
}

# ini_key KEY: the value of KEY in $CFG (first occurrence).
ini_key() { awk -F= -v k="$1" '{ gsub(/[ \t\r]/, "") } $1 == k { print $2; exit }' "$CFG"; }

# same_vals WHAT A.csv B.csv [N]: the decoded values (cap, sdd_min, sdd_max,
# flags, reason: columns 3-7; not the time, not the counter) of the monitor
# CSVs A and B are equal frame by frame, and so are their frame counts (or,
# with N, their first N frames, both having N). One process.
same_vals() {
    local r na nb nd
    r=$(awk -F, -v n="${4:-0}" '
        FNR == 1 { f++; next }
        n > 0 && FNR - 1 > n { next }
        { v = $3 "," $4 "," $5 "," $6 "," $7 }
        f == 1 { a[FNR - 1] = v; na = FNR - 1; next }
        { nb = FNR - 1; if (v != a[nb]) { d++; if (d <= 3) w = w sprintf(" frame %d: %s vs %s;", nb, a[nb], v) } }
        END { printf "%d %d %d%s\n", na, nb, d, w }' "$2" "$3")
    read -r na nb nd _ <<<"$r"
    if [ "$na" -gt 0 ] && [ "$na" = "$nb" ] && [ "$nd" = 0 ] && { [ "${4:-0}" = 0 ] || [ "$na" = "$4" ]; }; then
        log "ok: $1: $na frames, the same values frame by frame (cap, sdd_min, sdd_max, flags, reason)"
        return 0
    fi
    bad "$1: $na vs $nb frames, $nd differing (cap,sdd_min,sdd_max,flags,reason):${r#* * * }"
    return 1
}

# cmp_bytes A B: two candump logs of cap frames, line for line: prints the
# number of frames whose payload bytes 2-7 differ (+ 1000000 if the frame
# counts differ), of those whose bytes 0-1 (CRC; counter in byte 1's low
# nibble, reason in its high one) differ, and the first frame differing in
# bytes 2-7 (0: none).
cmp_bytes() {
    awk -F'#' 'NR == FNR { r[FNR] = $2; nr = FNR; next }
        { if (substr($2, 5) != substr(r[FNR], 5)) { n++; if (!f) f = FNR }
          if (substr($2, 1, 4) != substr(r[FNR], 1, 4)) d++ }
        END { if (FNR != nr) n += 1000000; print n + 0, d + 0, f + 0 }' "$2" "$1"
}

# align WHAT REF OBS [awk -v ...]: tests/hil/align.awk REF OBS; the result's
# key=value pairs into the array A; logs it.
declare -A A
align() {
    local what=$1 ref=$2 obs=$3 line w
    shift 3
    line=$(awk -v thr_ms=$STALL_MS -v period_ms=$PERIOD_MS "$@" -f "$ALIGN" "$ref" "$obs")
    A=()
    for w in $line; do
        A[${w%%=*}]=${w#*=}
    done
    log "$what: $line"
}

# check_aligned WHAT [EXPECTED_SKIPS]: the usual assertions on an align
# result (A): every frame aligned; skipped (beyond EXPECTED_SKIPS, e.g. a
# link outage's) + stale frames at most EXCUSE_PCT % of the frames.
check_aligned() {
    local ex=$((${A[skipped]:-0} - ${2:-0} + ${A[stale]:-0}))
    expect "$1: frames that could not be aligned (first)" "${A[fail]:-}" == 0
    expect "$1: replay frames skipped${2:+ (beyond the outage: $2)} + stale frames (<= $EXCUSE_PCT % of ${A[obs]:-0})" \
        "$ex" "<=" $((${A[obs]:-0} * EXCUSE_PCT / 100))
}

# off_grid REF OBS: the number of frames of candump log OBS whose time is
# not that of a frame of candump log REF, or not later than OBS's previous.
off_grid() {
    awk 'NR == FNR { r[substr($1, 2, length($1) - 2)] = 1; next }
        { t = substr($1, 2, length($1) - 2); if (!(t in r) || (FNR > 1 && t + 0 <= p)) n++; p = t + 0 }
        END { print n + 0 }' "$1" "$2"
}

# csv_t CSV K: the receive time (s) of frame K (1-based) of a monitor CSV.
csv_t() {
    local -a L
    mapfile -t -s "$2" -n 1 L <"$1"
    echo "${L[0]%%,*}"
}

# The daemon's last stderr line: "fsa-governor: stopped after N ticks, M
# frames, K ticks skipped (late)".
gov_frames() {
    local l f=""
    while IFS= read -r l; do
        [[ $l =~ stopped\ after\ [0-9]+\ ticks,\ ([0-9]+)\ frames ]] && f=${BASH_REMATCH[1]}
    done <"$1"
    echo "$f"
}

# start_candump NAME: candump -D -L $IF (-D: survive the interface going
# down) into $T/NAME.candump, waits until it records; pid in cd_pid.
start_candump() {
    local f=$T/$1.candump
    candump -D -L "$IF" >"$f" 2>"$T/$1.candump.err" &
    cd_pid=$!
    bg_pids+=("$cd_pid")
    wait_until 20 probe_file "$f" || bad "candump did not start"
}
probe_file() { cansend "$IF" 7FF#02 && nap 0.1 && has "$1" ' 7FF#02'; }
stop_candump() { # NAME: stop it, keep only the cap frames in $T/NAME.cap
    nap 0.2
    kill -INT "$cd_pid" 2>/dev/null
    wait "$cd_pid" 2>/dev/null
    grep " $ID#" "$T/$1.candump" >"$T/$1.cap"
    cp "$T/$1.cap" "$RES/$1.candump.log" 2>/dev/null
}

# The witness sender (see above), until stop_witness.
start_witness() { # NAME
    "$SND" --iface "$IF" --id 0x$WITNESS_ID --period-ms $PERIOD_MS --duration-s 100 --retry-ms 100 \
        >"$T/$1.wit" 2>&1 &
    wit_pid=$!
    bg_pids+=("$wit_pid")
}
stop_witness() {
    kill -TERM "$wit_pid" 2>/dev/null
    wait "$wit_pid" 2>/dev/null
}

# stalls NAME [MAX [T_DOWN T_UP]]: the daemon's periods in candump's
# capture $T/NAME.candump (its first MAX frames, if MAX > 0: those the
# monitor saw) against the witness's (see above). Sets V[...]: periods,
# gaps (periods > the timeout), outage (of those, the one spanning a link
# outage from T_DOWN to T_UP: the witness loses its frames then too),
# vm_gaps (whole-VM stalls), own_gaps (the others),
# vm_periods (periods in a whole-VM stall, any length), and over the
# periods outside whole-VM stalls: max_dev (max |period - 20|), p99, std,
# mean, max; list: the gaps, "t:ms:witness_ms:vm|own".
declare -A V
stalls() {
    local line w
    line=$(awk -v id="$ID" -v wid="$WITNESS_ID" -v to="$DTIMEOUT_MS" -v per="$PERIOD_MS" -v max="${2:-0}" \
        -v down="${3:-0}" -v up="${4:-0}" '
        { t = substr($1, 2, length($1) - 2) + 0; split($3, a, "#") }
        a[1] == id { if (max > 0 && dn >= max) exit; dn++; dt[dn] = t }
        a[1] == wid { wn++; wt[wn] = t }
        END {
            for (k = 2; k <= wn; k++) if ((wt[k] - wt[k - 1]) * 1000 > 1.5 * per) { gn++; ga[gn] = wt[k - 1]; gb[gn] = wt[k] }
            for (k = 2; k <= dn; k++) {
                p = (dt[k] - dt[k - 1]) * 1000; ov = 0
                for (g = 1; g <= gn; g++) {
                    lo = ga[g] > dt[k - 1] ? ga[g] : dt[k - 1]; hi = gb[g] < dt[k] ? gb[g] : dt[k]
                    if ((hi - lo) * 1000 > ov) ov = (hi - lo) * 1000
                }
                vm = (p > 1.5 * per) && (ov >= p - 2 * per)
                outage = up > 0 && dt[k - 1] <= up && dt[k] >= down
                if (p > to) { gaps++; if (outage) out++; else if (vm) vg++; else og++
                    l = l sprintf("%s%.3f:%.1f:%.1f:%s", l == "" ? "" : ",", dt[k], p, ov, outage ? "outage" : vm ? "vm" : "own") }
                if (vm || outage) { vp++; continue }
                n++; q[n] = p; sum += p; d = p - per; if (d < 0) d = -d; if (d > md) md = d; if (p > mx) mx = p
            }
            # p99 as the monitor computes it: sorted[(n - 1) * 0.99]
            for (i = 2; i <= n; i++) { v = q[i]; for (j = i - 1; j >= 1 && q[j] > v; j--) q[j + 1] = q[j]; q[j + 1] = v }
            mean = n ? sum / n : 0
            for (i = 1; i <= n; i++) ss += (q[i] - mean) * (q[i] - mean)
            printf "periods=%d gaps=%d outage=%d vm_gaps=%d own_gaps=%d vm_periods=%d max_dev=%.3f p99=%.3f std=%.3f mean=%.3f max=%.3f witness=%d list=%s\n",
                dn - 1, gaps, out, vg, og, vp, md, (n ? q[int((n - 1) * 0.99) + 1] : 0), (n > 1 ? sqrt(ss / (n - 1)) : 0),
                mean, mx, wn, (l == "" ? "-" : l)
        }' "$T/$1.candump")
    V=()
    for w in $line; do
        V[${w%%=*}]=${w#*=}
    done
    log "timing on $IF (candump, witness ID $WITNESS_ID): $line"
}

# check_timeouts WHAT MONITOR_RC [OUTAGES]: the monitor found no violation
# but timeouts, each a gap > the timeout in candump's capture (stalls), and
# every such gap is a whole-VM stall or, with OUTAGES (default 0), one of
# that many link outages.
check_timeouts() {
    local outages=${3:-0}
    expect "$1: crc_errors + counter15 + content + dlc errors" \
        "$((${M[crc_errors]:-1} + ${M[counter15]:-1} + ${M[content_errors]:-1} + ${M[dlc_errors]:-1}))" == 0
    expect "$1: monitor timeouts (gap > $DTIMEOUT_MS ms) = such gaps in candump's capture" "${M[timeouts]:-}" == "${V[gaps]:-x}"
    expect_rt "$1: gaps > $DTIMEOUT_MS ms that are neither whole-VM stalls nor the outage" "${V[own_gaps]:-}" == 0
    [ "$outages" = 0 ] || expect "$1: gaps > $DTIMEOUT_MS ms at the link outage" "${V[outage]:-}" == "$outages"
    if [ "${V[gaps]:-0}" -gt 0 ]; then
        [ "${V[vm_gaps]:-0}" -gt 0 ] && log "$1: ${V[vm_gaps]} gap(s) > $DTIMEOUT_MS ms were whole-VM stalls (the witness stalled too)"
        expect "$1: monitor exit status (3: only those timeouts)" "$2" == 3
    else
        expect "$1: monitor exit status (no violation)" "$2" == 0
    fi
}

# (a) The recorded drive through the daemon onto the bus: the monitor must
# see every frame valid, continuous and in time, candump -L sees them on
# the bus, and they are fsa-replay's (see "What is compared").
t_daemon_replay() {
    local n rc grc gf t0 k nk nb nd01 first
    n=$(($(wc -l <"$FIX/drive.ref.csv") - 1))
    log "$BUILD_KIND build: timeout ${DTIMEOUT_MS} ms, stall ${STALL_MS} ms; reference: fsa-replay drive.lcmlog" \
        "--config data/governor.ini: $n frames, monitor --log: $(sed -n 's/^summary: \(frames=[0-9]* valid=[0-9]*\).*violations=\([0-9]*\)/\1 violations=\2/p' "$FIX/drive.ref.mon")"
    # The log through the VM's page cache (9p, cache=loose): no host round
    # trips in the daemon's reads (a harness artefact, not the daemon's).
    cat "$DRIVE" >/dev/null
    start_candump daemon
    start_witness daemon
    start_monitor daemon --duration-s 90 --stop-idle-ms $STOP_IDLE_MS --timeout-ms $DTIMEOUT_MS
    t0=$(now)
    timeout -k 5 80 "$GOV" --config "$CFG" --lcm-url "file://$DRIVE?speed=1" --can-if "$IF" \
        --candump "$T/daemon.own" >"$T/daemon.gov" 2>&1
    grc=$?
    log "fsa-governor --config data/governor.ini --lcm-url 'file://$DRIVE?speed=1' --can-if $IF" \
        "--candump F: ran $(elapsed "$t0") s, exit $grc"
    indent "$T/daemon.gov"
    finish "$mon_pid" # ends $STOP_IDLE_MS after the last frame
    rc=$?
    stop_witness
    stop_candump daemon
    show_monitor daemon
    mon daemon
    stalls daemon
    cp "$T/daemon.gov" "$RES/daemon.gov" 2>/dev/null
    cp "$T/daemon.own" "$RES/daemon.own.candump" 2>/dev/null
    gf=$(gov_frames "$T/daemon.gov")
    gov daemon
    expect "fsa-governor exit status" "$grc" == 0
    expect "fsa-governor frames (fsa-replay: $n)" "$gf" "<=" "$n"
    expect "fsa-governor CAN port: sent (= its frames)" "${G[sent]:-}" == "$gf"
    expect "fsa-governor CAN port: tx_full + tx_errors + dropped_down" \
        "$((${G[tx_full]:-1} + ${G[tx_errors]:-1} + ${G[dropped_down]:-1}))" == 0
    expect "fsa-governor CAN port: down at the end" "${G[down]:-}" == 0
    expect "monitor frames (= the daemon's)" "${M[frames]:-}" == "$gf"
    expect "monitor valid frames" "${M[valid]:-}" == "$gf"
    expect "counter_errors (repeats + jumps)" "${M[counter_errors]:-}" == 0
    check_timeouts "monitor" "$rc"
    mapfile -t k <"$T/daemon.cap"
    nk=${#k[@]}
    log "candump -L $IF during the run, first 10 of $nk frames with ID $ID:"
    printf '    %s\n' "${k[@]:0:10}"
    expect "candump -L frames with ID $ID (= the daemon's)" "$nk" == "$gf"
    # bus = daemon
    read -r nb nd01 first < <(cmp_bytes "$T/daemon.cap" "$T/daemon.own")
    [ "${first:-0}" = 0 ] && first="" || first=" (first: frame $first)"
    expect "frames on the bus whose bytes 2-7 differ from the daemon's own log$first" "$nb" == 0
    # One encoding (fsa_loop_deliver): the CRC and the counter too.
    expect "frames on the bus whose bytes 0-1 (CRC, counter) differ from the daemon's own log" "$nd01" == 0
    # Late ticks skip whole periods: every tick of the daemon's, hence every
    # frame's time in its own log, is one of fsa-replay's.
    expect "frames in the daemon's own log at a time that is not one of fsa-replay's (off the tick grid)" \
        "$(off_grid "$FIX/drive.ref.candump" "$T/daemon.own")" == 0
    # bus ~ replay
    align "monitor's frames on $IF vs fsa-replay's" "$FIX/drive.ref.csv" "$T/daemon.csv"
    check_aligned "bus vs replay"
    expect "bus vs replay: replay frames after the daemon's last" "${A[trailing_ref]:-}" == 0
    expect "bus vs replay: frames beyond the replay's" "${A[trailing_obs]:-}" == 0
    if [ "${A[skipped]:-1}" = 0 ] && [ "${A[stale]:-1}" = 0 ]; then
        log "ok: no stall made a difference: $gf frames = fsa-replay's $n, value for value"
        if cmp -s "$T/daemon.own" "$FIX/drive.ref.candump"; then
            log "ok: the daemon's --candump log = fsa-replay's --candump log, byte for byte (times, counters, CRCs)"
        else
            bad "the daemon's --candump log differs from fsa-replay's (daemon < > replay):"
            diff "$T/daemon.own" "$FIX/drive.ref.candump" | head -9 | sed 's/^/    /'
        fi
    else
        log "the daemon fell behind real time: ${A[skipped]} replay frames skipped, ${A[stale]} stale" \
            "(events: ${A[events]}); its --candump log differs from fsa-replay's there"
    fi
    "$MON" --log "$T/daemon.cap" --period-ms $PERIOD_MS --timeout-ms $DTIMEOUT_MS --summary-only >"$T/daemon_log.mon" 2>&1
    rc=$?
    mon daemon_log
    log "monitor --log on candump's capture (kernel timestamps):"
    indent "$T/daemon_log.mon" "summary:"
    expect "monitor --log on candump's capture: frames" "${M[frames]:-}" == "$gf"
    expect "monitor --log on candump's capture: counter_errors" "${M[counter_errors]:-}" == 0
    check_timeouts "monitor --log on candump's capture" "$rc"
}

# (b) The frame period on the bus during (a): the ticks follow the log's
# pacing (LCM's file:// provider at speed=1), so the period is the log's
# 20 ms plus the scheduling of provider, daemon and kernel. Asserted over
# candump's kernel timestamps, whole-VM stalls (the witness's) left out;
# the monitor's own figures (all periods) are printed beside them.
t_daemon_jitter() {
    if [ ! -s "$T/daemon.candump" ] || [ ! -s "$T/daemon.mon" ]; then
        bad "no capture from daemon_replay"
        return
    fi
    mon daemon
    stalls daemon
    local tol lo hi
    to_micro "$MEAN_TOL_MS"
    tol=$REPLY
    fmt_micro $((PERIOD_MS * 1000000 - tol)) 3
    lo=$REPLY
    fmt_micro $((PERIOD_MS * 1000000 + tol)) 3
    hi=$REPLY
    log "period on $IF, monitor ($BUILD_KIND build; ms, 20 nominal; all ${M[frames]:-} frames): min ${M[period_min_ms]:-}" \
        "max ${M[period_max_ms]:-} mean ${M[period_mean_ms]:-} std ${M[period_std_ms]:-} p99 ${M[period_p99_ms]:-}" \
        "jitter max ${M[jitter_max_ms]:-}"
    log "period on $IF, candump, ${V[vm_periods]:-?} period(s) in whole-VM stalls left out: max ${V[max]:-}" \
        "mean ${V[mean]:-} std ${V[std]:-} p99 ${V[p99]:-} jitter max ${V[max_dev]:-}"
    expect_rt "jitter: max |period - 20 ms| (ms)" "${V[max_dev]:-}" "<=" $JITTER_MS
    expect_rt "p99 period (ms)" "${V[p99]:-}" "<=" $P99_MS
    expect_rt "std of the period (ms)" "${V[std]:-}" "<=" $STD_MS
    # (the mean over all frames: leaving the stalls out biases it low)
    expect "mean period, all frames (ms)" "${M[period_mean_ms]:-}" ">=" "$lo"
    expect "mean period, all frames (ms)" "${M[period_mean_ms]:-}" "<=" "$hi"
    {
        echo "daemon_replay ($BUILD_KIND) monitor $(grep '^summary:' "$T/daemon.mon")"
        echo "daemon_replay ($BUILD_KIND) candump periods=${V[periods]} vm_periods=${V[vm_periods]} max=${V[max]} mean=${V[mean]} std=${V[std]} p99=${V[p99]} max_dev=${V[max_dev]} gaps=${V[list]}"
    } >>"$RES/jitter.txt" 2>/dev/null
}

# (c) Poses stop at 10 s (tiles go on): once the last pose is older than
# pose_max_age_ms, the bus must carry cap 0 with STOP and STALE_POSE, within
# pose_max_age + one period (+ STOP_ALLOW_MS) of the last pose, and keep it.
t_daemon_pose_cut() {
    local age period kp tp ks ts need gpid grc rc lat_ref lat_pose lat_cap t_kp t_ks t_kc
    local bkp bks mks nstop own_t own_lat line
    age=$(ini_key pose_max_age_ms)
    period=$(awk -v r="$(ini_key rate_hz)" 'BEGIN { printf "%.0f", 1000 / r }')
    log "data/governor.ini: pose_max_age_ms=$age, control period ${period} ms; $(cat "$FIX/cut.scene.txt")"
    # Reference: kp = the tick at the last pose's time (the last tick before
    # the replay counts it; its frame goes out as that pose arrives), ks =
    # the first STOP + STALE_POSE frame after it.
    read -r kp tp < <(awk -F, 'NR > 1 { p[NR - 1] = $10; t[NR - 1] = $1; n = NR - 1 }
        END { for (k = n; k >= 1; k--) if (p[k] < p[n]) { print k, t[k]; exit } }' "$FIX/cut.ref.status")
    read -r ks ts < <(awk -F, -v kp="${kp:-0}" 'NR > 1 && NR - 1 > kp && $3 == 0 && $6 % 2 == 1 &&
        int($6 / 64) % 2 == 1 && $7 == 8 { print NR - 1, $1; exit }' "$FIX/cut.ref.csv")
    if [ -z "${kp:-}" ] || [ -z "${ks:-}" ]; then
        bad "reference: no last pose ($kp) or no STALE_POSE stop ($ks) in fsa-replay of cut.lcmlog"
        return
    fi
    lat_ref=$(awk -v a="$tp" -v b="$ts" 'BEGIN { printf "%.0f", (b * 1e6 - a) / 1000 }')
    log "reference (fsa-replay, log time): last pose at tick $kp (t=$tp us), first STALE_POSE stop: frame $ks" \
        "(t=$ts s), ${lat_ref} ms later"
    expect "reference: stop after the last pose (ms, log time)" "$lat_ref" ">" "$age"
    expect "reference: stop after the last pose (ms, log time)" "$lat_ref" "<=" $((age + period))
    need=$((ks + 50)) # and 1 s of stop frames, past the tile sweeps at 10.5 and 11 s
    cp "$FIX/cut.lcmlog" "$T/cut.lcmlog" # tmpfs, not the results share over 9p
    # The monitor stops at frame $need (no trailing timeout) and the script
    # waits without polling (no process competes with the daemon); then the
    # daemon is stopped (SIGTERM: a clean stop, exit 0).
    start_candump cut
    start_witness cut
    start_monitor cut --frames $need --duration-s 45 --timeout-ms $DTIMEOUT_MS
    "$GOV" --config "$CFG" --lcm-url "file://$T/cut.lcmlog?speed=1" --can-if "$IF" --candump "$T/cut.own" \
        >"$T/cut.gov" 2>&1 &
    gpid=$!
    bg_pids+=("$gpid")
    finish "$mon_pid"
    rc=$?
    if kill -0 "$gpid" 2>/dev/null; then
        kill -TERM "$gpid"
    else
        bad "fsa-governor ended before it was stopped"
    fi
    wait "$gpid"
    grc=$?
    stop_witness
    stop_candump cut
    indent "$T/cut.gov"
    show_monitor cut
    mon cut
    stalls cut $need
    expect "fsa-governor exit status (SIGTERM)" "$grc" == 0
    expect "monitor frames" "${M[frames]:-}" == $need
    expect "counter_errors" "${M[counter_errors]:-}" == 0
    check_timeouts "monitor" "$rc"
    # bus = daemon (the monitor's frames: the first $need of the daemon's)
    "$MON" --log "$T/cut.own" --period-ms $PERIOD_MS --timeout-ms 1e7 --out "$T/cut.own.csv" >/dev/null 2>&1
    same_vals "the monitor's frames vs the daemon's own log (first $need)" "$T/cut.own.csv" "$T/cut.csv" $need
    # bus ~ replay, and where the stop is in it
    align "monitor's frames on $IF vs fsa-replay's of cut.lcmlog" "$FIX/cut.ref.csv" "$T/cut.csv" -v map="$T/cut.map"
    check_aligned "bus vs replay"
    # bkp: the bus frame aligned with tick kp (or the first after it);
    # bks: the first STOP + STALE_POSE frame after it, and mks its replay
    # frame; nstop: frames after bks that are not stop frames.
    read -r bkp bks mks nstop < <(awk -F, -v kp="$kp" 'NR == FNR { split($0, x, " "); m[x[1]] = x[2]; next }
        FNR == 1 { next }
        { k = FNR - 1; st = ($3 == 0 && $6 % 2 == 1 && int($6 / 64) % 2 == 1 && $7 == 8)
          if (!bkp && m[k] >= kp) bkp = k
          if (bkp && !bks && st) bks = k
          else if (bks && !st) n++ }
        END { print bkp + 0, bks + 0, m[bks] + 0, n + 0 }' "$T/cut.map" "$T/cut.csv")
    if [ "${bkp:-0}" = 0 ] || [ "${bks:-0}" = 0 ]; then
        bad "on $IF: no frame at the last pose ($bkp) or no STOP + STALE_POSE frame after it ($bks)"
        return
    fi
    expect "the stop frame's place in the replay (frame $ks: not earlier)" "$mks" ">=" "$ks"
    # In log time, from the daemon's own log: its stop frame's tick.
    line=$(sed -n "${bks}p" "$T/cut.own")
    own_t=${line#(}
    own_t=${own_t%%)*}
    to_micro "$own_t"
    own_lat=$(((REPLY - tp) / 1000))
    log "the daemon's stop frame $bks: tick t=$own_t s (its own log), ${own_lat} ms after the last pose (log time)"
    expect "the daemon's stop after the last pose (ms, log time)" "$own_lat" ">" "$age"
    expect "the daemon's stop after the last pose (ms, log time; + a period if it skipped a tick)" \
        "$own_lat" "<=" $((age + 2 * period))
    t_kp=$(csv_t "$T/cut.csv" "$bkp")
    t_kc=$(csv_t "$T/cut.csv" $((bks - 1)))
    t_ks=$(csv_t "$T/cut.csv" "$bks")
    lat_pose=$(ms_between "$t_kp" "$t_ks")
    lat_cap=$(ms_between "$t_kc" "$t_ks")
    log "on $IF: frame $bkp (sent as the last pose arrived) at $t_kp, last cap > 0 (frame $((bks - 1))) at $t_kc," \
        "first STOP+STALE_POSE (frame $bks) at $t_ks"
    log "stop latency: ${lat_pose} ms after the last pose, ${lat_cap} ms after the last frame with cap > 0" \
        "(bound $age + $period + $STOP_ALLOW_MS = $((age + period + STOP_ALLOW_MS)) ms)"
    expect "stop latency from the last pose (ms)" "$lat_pose" "<=" $((age + period + STOP_ALLOW_MS))
    expect "stop latency from the last pose (ms; not before pose_max_age)" "$lat_pose" ">=" "$age"
    expect "stop latency from the last frame with cap > 0 (ms)" "$lat_cap" "<=" $((period + STOP_ALLOW_MS))
    expect "frames after the stop that are not cap 0 + STOP + STALE_POSE" "$nstop" == 0
    log "frames $bks..$need on $IF: $(sed -n "$((bks + 1))p" "$T/cut.csv")" \
        "(t,counter,cap,sdd_min,sdd_max,flags,reason,status)"
}

# (d) $IF down for 1 s and up again during a daemon run: the daemon keeps
# running and ends cleanly (exit 0 after --duration); frames resume on the
# bus; the only frames missing are those of the outage (one block), and
# the rest are fsa-replay's.
t_daemon_link_bounce() {
    local gpid grc rc t_down t_up i gap others resume tr gf nbus blocks
    cat "$DRIVE" >/dev/null
    start_candump dbounce
    start_witness dbounce
    start_monitor dbounce --duration-s 60 --timeout-ms $DTIMEOUT_MS
    "$GOV" --config "$CFG" --lcm-url "file://$DRIVE?speed=1" --can-if "$IF" --candump "$T/dbounce.own" \
        --duration 8 >"$T/dbounce.gov" 2>&1 &
    gpid=$!
    bg_pids+=("$gpid")
    wait_until 20 rows_ge "$T/dbounce.csv" 0 50 || bad "no 50 frames before the link change"
    t_down=$(now)
    ip link set "$IF" down || bad "ip link set $IF down failed"
    nap 1 # sleep 1, without a process
    ip link set "$IF" up || bad "ip link set $IF up failed"
    t_up=$(now)
    log "link down at $t_down, up again at $t_up (ip link set $IF down; sleep 1; ip link set $IF up)"
    kill -0 "$gpid" 2>/dev/null || bad "fsa-governor died during the bounce"
    wait_until 10 rows_ge "$T/dbounce.csv" "$t_up" 50 || bad "fewer than 50 frames after the link came back"
    kill -TERM "$mon_pid"
    finish "$mon_pid"
    rc=$?
    kill -0 "$gpid" 2>/dev/null || bad "fsa-governor ended before its --duration 8 (before the monitor was stopped)"
    wait_until 15 has "$T/dbounce.gov" "stopped after" || kill -TERM "$gpid"
    wait "$gpid"
    grc=$?
    stop_witness
    stop_candump dbounce
    indent "$T/dbounce.gov"
    show_monitor dbounce
    mon dbounce
    gf=$(gov_frames "$T/dbounce.gov")
    nbus=$(wc -l <"$T/dbounce.cap")
    gov dbounce
    expect "fsa-governor exit status (after --duration 8)" "$grc" == 0
    # Reported: one stderr line each way (the status on LCM carries the
    # same state: can_state, test_lcm_daemon.c:test_can_missing_reported),
    # and the port's counters at exit.
    if has "$T/dbounce.gov" "CAN $IF down (" && has "$T/dbounce.gov" "CAN $IF up again"; then
        log "ok: the daemon reported the link going down and coming back (stderr)"
    else
        bad "the daemon did not report the link going down and coming back on stderr"
    fi
    expect "fsa-governor CAN port: down_events" "${G[down_events]:-}" ">=" 1
    expect "fsa-governor CAN port: reopens" "${G[reopens]:-}" ">=" 1
    expect "fsa-governor CAN port: dropped_down" "${G[dropped_down]:-}" ">=" 1
    expect "fsa-governor CAN port: down at the end" "${G[down]:-}" == 0
    expect "fsa-governor CAN port: tx_errors" "${G[tx_errors]:-}" == 0
    expect "fsa-governor CAN port: sent - frames on the bus (lost in the kernel at the transition)" \
        "$((${G[sent]:-0} - nbus))" "<=" 2
    expect "fsa-governor CAN port: sent - frames on the bus" "$((${G[sent]:-0} - nbus))" ">=" 0
    expect "frames after the link came back" "$(rows_after "$T/dbounce.csv" "$t_up")" ">=" 50
    expect "crc_errors" "${M[crc_errors]:-}" == 0
    expect "counter repeats" "${M[repeats]:-}" == 0
    # The port's counter advances only for frames the kernel accepted: the
    # outage itself leaves no counter gap, but a frame accepted in the
    # instant of the transition may be lost in the kernel (one jump).
    expect "counter jumps (at the transition)" "${M[jumps]:-}" "<=" 1
    stalls dbounce "${M[frames]:-0}" "$t_down" "$t_up"
    check_timeouts "monitor" "$rc" 1
    # The outage row i: the one timeout, any jump on it too; nothing else.
    # (others: events that are not timeouts; late: other timeouts, a
    # real-time figure: expect_rt)
    read -r i gap others late resume tr < <(awk -F, -v tup="$t_up" 'NR == 1 { next }
        { k = NR - 1; t[k] = $1
          if ($8 != "ok") ev = ev sprintf("%s%d:%s", ev == "" ? "" : ",", k, $8)
          if ($8 ~ /timeout/ && !i) i = k; else if ($8 == "timeout") lt++; else if ($8 != "ok") o++ }
        END { if (!i) { print 0, 0, o + 0, lt + 0, 0, "-"; exit }
              printf "%d %.1f %d %d %.1f %s\n", i, (t[i] - t[i - 1]) * 1000, o + 0, lt + 0, (t[i] - tup) * 1000, ev }' "$T/dbounce.csv")
    log "monitor events (frame:status): $tr"
    if [ "${i:-0}" = 0 ]; then
        bad "no outage seen by the monitor"
        return
    fi
    expect "frames with an event other than a timeout" "$others" == 0
    expect_rt "frames with a timeout other than at the outage" "$late" == 0
    log "outage on $IF: ${gap} ms between frames $((i - 1)) and $i; first frame ${resume} ms after 'ip link set up' returned"
    # The port re-opens at most FSA_CAN_DEFAULT_RETRY_US = 500 ms after its
    # previous attempt: frames resume within 500 ms + a period of the link
    # coming up, + 200 ms for TCG.
    expect "frames resume after the link came up (ms)" "$resume" "<=" 720
    # bus = daemon: the daemon's own log holds the frames it sent (one
    # encoding, one counter: fsa_loop_deliver), none of the outage's;
    # candump's capture (the whole run) against it, exactly, but for at
    # most the frames the kernel accepted at the transition and lost.
    expect "daemon frames dropped while down (>= 1 s of frames)" "$((gf - ${G[sent]:-0}))" ">=" $((1000 / PERIOD_MS - 2))
    expect "daemon's own log: frames (= sent)" "$(wc -l <"$T/dbounce.own")" == "${G[sent]:-}"
    align "candump's frames vs the daemon's own log" "$T/dbounce.own" "$T/dbounce.cap" -v thr_ms=500 -v short_ms=0 -v subst=0
    expect "bus vs daemon: frames that could not be aligned" "${A[fail]:-}" == 0
    expect "bus vs daemon: stale frames" "${A[stale]:-}" == 0
    blocks=${A[events]:-}
    blocks=${blocks//[!@]/}
    expect "bus vs daemon: blocks of frames missing (lost in the kernel at the transition)" "${#blocks}" "<=" 1
    expect "bus vs daemon: frames missing = frames sent - frames on the bus" "${A[skipped]:-}" == $((${G[sent]:-0} - nbus))
    expect "bus vs daemon: daemon frames after the last on the bus" "${A[trailing_ref]:-}" == 0
    # bus ~ replay (the outage is a stall: its frames are skipped)
    local drops=$((gf - nbus))
    align "monitor's frames on $IF vs fsa-replay's" "$FIX/drive.ref.csv" "$T/dbounce.csv"
    check_aligned "bus vs replay" "$drops"
}

# (e) Corrupted frames injected with cansend into a daemon run: the
# stand-in catches each one (two with a flipped bit: CRC; one of DLC 2),
# and the daemon's own frames stay valid and continuous around them.
t_daemon_inject() {
    local gpid grc rc f d bad1 x gf
    cat "$DRIVE" >/dev/null
    start_monitor dinject --duration-s 60 --stop-idle-ms $STOP_IDLE_MS --timeout-ms $DTIMEOUT_MS
    "$GOV" --config "$CFG" --lcm-url "file://$DRIVE?speed=1" --can-if "$IF" --duration 6 \
        >"$T/dinject.gov" 2>&1 &
    gpid=$!
    bg_pids+=("$gpid")
    wait_until 20 rows_ge "$T/dinject.csv" 0 50 || bad "no 50 frames from the daemon"
    # A frame of this drive (fsa-replay's frame 100) with bit 4 of byte 3
    # flipped, and a frame of DLC 2, between the daemon's frames.
    mapfile -t -s 100 -n 1 f <"$FIX/drive.ref.candump"
    d=${f[0]##*#}
    bad1="$ID#${d:0:6}$(printf '%02X' $((0x${d:6:2} ^ 0x10)))${d:8}"
    log "injected with cansend during the run: $bad1 (frame 100, one bit flipped), $ID#0011, $bad1"
    for x in "$bad1" "$ID#0011" "$bad1"; do
        cansend "$IF" "$x" || bad "cansend $x"
        nap 0.1
    done
    wait "$gpid"
    grc=$?
    finish "$mon_pid" # ends $STOP_IDLE_MS after the last frame
    rc=$?
    indent "$T/dinject.gov"
    show_monitor dinject
    mon dinject
    gf=$(gov_frames "$T/dinject.gov")
    expect "fsa-governor exit status (after --duration 6)" "$grc" == 0
    expect "monitor exit status (violations)" "$rc" == 3
    expect "monitor frames (the daemon's + 3 injected)" "${M[frames]:-}" == $((${gf:-0} + 3))
    expect "monitor valid frames (= the daemon's)" "${M[valid]:-}" == "${gf:-x}"
    expect "crc_errors (the two bit flips)" "${M[crc_errors]:-}" == 2
    expect "dlc_errors" "${M[dlc_errors]:-}" == 1
    expect "counter_errors (the daemon's counter runs on)" "${M[counter_errors]:-}" == 0
    expect "content_errors + counter15" "$((${M[content_errors]:-1} + ${M[counter15]:-1}))" == 0
    log "timeouts (a whole-VM stall would show here; not asserted): ${M[timeouts]:-}"
}

# [can] id above 0x7FF: the daemon sends 29-bit extended frames
# (CAN_EFF_FLAG). candump shows the 8-digit ID; the stand-in listening on
# that ID receives every frame and finds each valid and continuous; one
# listening on the standard ID with the same low 11 bits (0x1A0) receives
# none (the receive filter includes the format). A short run (3 s).
EXT_ID=18FEF1A0
t_daemon_ext_id() {
    local grc rc std_pid rc_std gf k nk nstd nown nb nd01 first
    sed "s/^id = .*/id = 0x$EXT_ID/" "$CFG" >"$T/ext.ini"
    log "config: data/governor.ini with $(grep '^id = ' "$T/ext.ini")"
    cat "$DRIVE" >/dev/null
    start_candump ext
    start_monitor ext_std --id 0x${EXT_ID:5} --duration-s 60
    std_pid=$mon_pid
    start_monitor ext --id 0x$EXT_ID --duration-s 60 --stop-idle-ms $STOP_IDLE_MS --timeout-ms $DTIMEOUT_MS
    "$GOV" --config "$T/ext.ini" --lcm-url "file://$DRIVE?speed=1" --can-if "$IF" --duration 3 \
        --candump "$T/ext.own" >"$T/ext.gov" 2>&1
    grc=$?
    indent "$T/ext.gov"
    finish "$mon_pid" # ends $STOP_IDLE_MS after the last frame
    rc=$?
    kill -TERM "$std_pid"
    finish "$std_pid"
    rc_std=$?
    nap 0.2
    kill -INT "$cd_pid" 2>/dev/null
    wait "$cd_pid" 2>/dev/null
    grep " $EXT_ID#" "$T/ext.candump" >"$T/ext.cap"
    cp "$T/ext.cap" "$RES/ext.candump.log" 2>/dev/null
    show_monitor ext
    show_monitor ext_std
    gf=$(gov_frames "$T/ext.gov")
    gov ext
    mapfile -t k <"$T/ext.cap"
    nk=${#k[@]}
    log "candump -L $IF, first 3 of $nk frames with ID $EXT_ID:"
    printf '    %s\n' "${k[@]:0:3}"
    nstd=$(grep -c " ${EXT_ID:5}#" "$T/ext.candump")
    nown=$(grep -c " $EXT_ID#" "$T/ext.own")
    expect "fsa-governor exit status (after --duration 3)" "$grc" == 0
    expect "fsa-governor frames" "${gf:-0}" ">" 50
    expect "fsa-governor CAN port: sent (= its frames)" "${G[sent]:-}" == "${gf:-x}"
    expect "its --candump log: frames with the extended ID $EXT_ID" "$nown" == "${gf:-x}"
    expect "candump -L frames with the extended ID $EXT_ID (= the daemon's)" "$nk" == "${gf:-x}"
    expect "candump -L frames with the standard ID ${EXT_ID:5}" "$nstd" == 0
    read -r nb nd01 first < <(cmp_bytes "$T/ext.cap" "$T/ext.own")
    expect "frames on the bus whose bytes 2-7 differ from the daemon's own log" "$nb" == 0
    mon ext
    expect "monitor --id 0x$EXT_ID: frames (= the daemon's)" "${M[frames]:-}" == "${gf:-x}"
    expect "monitor --id 0x$EXT_ID: valid frames" "${M[valid]:-}" == "${gf:-x}"
    expect "monitor --id 0x$EXT_ID: counter_errors" "${M[counter_errors]:-}" == 0
    expect "monitor --id 0x$EXT_ID: crc + dlc + content errors" \
        "$((${M[crc_errors]:-1} + ${M[dlc_errors]:-1} + ${M[content_errors]:-1}))" == 0
    log "monitor --id 0x$EXT_ID: exit $rc, timeouts ${M[timeouts]:-} (a whole-VM stall would show here; not asserted)"
    mon ext_std
    expect "monitor --id 0x${EXT_ID:5} (standard): frames" "${M[frames]:-}" == 0
    expect "monitor --id 0x${EXT_ID:5} exit status (3: no frame with the ID)" "$rc_std" == 3
}

# A receive socket gets only its own ID, from its first moment: its filter
# is set before bind() (bound first, it would take every ID until then).
# The flood: back-to-back frames of the witness ID 0x3A1 (tx_full counted
# when the queue is full; the CAN core loops each accepted one back to the
# local sockets at once). Ten monitor start-ups on 0x3A0 meanwhile.
t_rx_filter() {
    local k spid frames=0 runs=0
    "$SND" --iface "$IF" --id 0x$WITNESS_ID --burst 1000000000 >"$T/flood.snd" 2>&1 &
    spid=$!
    bg_pids+=("$spid")
    nap 0.3
    for k in 1 2 3 4 5 6 7 8 9 10; do
        "$MON" -i "$IF" --period-ms $PERIOD_MS --duration-s 0.2 --summary-only >"$T/flt.mon" 2>&1
        mon flt
        frames=$((frames + ${M[frames]:-1}))
        runs=$((runs + 1))
    done
    kill -INT "$spid" 2>/dev/null
    wait "$spid"
    snd flood
    log "flood of ID $WITNESS_ID during $runs monitor start-ups on ID $ID: sender sent=${S[sent]:-?} tx_full=${S[tx_full]:-?}"
    expect "flood: frames the sender got onto the bus" "${S[sent]:-0}" ">" 1000
    expect "monitor start-ups on ID $ID" "$runs" == 10
    expect "frames they received (all of ID $WITNESS_ID)" "$frames" == 0
}

# The closed loop through the daemon (fsa-drive --daemon, lock-step on the
# daemon's sim clock; fixtures.sh made the host's reference run over the
# daemon's candump FIFO). LCM's udpm needs a multicast route: the VM has no
# network but lo, so one is added to lo (and removed) if none exists; and a
# sensor tick's burst of tiles (~20 messages of 8 kB) needs more than the
# VM kernel's 208 kB socket buffers: net.core.rmem_max is raised to the
# 4 MB fsa-drive asks for (LCM's multicast setup), and restored.
declare -A DR DRR
load_drive() { # FILE ARRAY: the key=value pairs of fsa-drive's summary line
    local -n arr=$2
    local l="" w
    arr=()
    [ -f "$1" ] && IFS= read -r l <"$1"
    for w in $l; do
        [[ $w == *=* ]] && arr[${w%%=*}]=${w#*=}
    done
}
t_daemon_drive() {
    local scene=$ROOT/data/hill-crater route_added=0 rmem_old="" url rc t0 nk f
    local -a loop caps
    ip link set lo up 2>/dev/null
    if ! ip route get 239.255.76.67 >/dev/null 2>&1; then
        ip route add 224.0.0.0/4 dev lo && route_added=1 || bad "no multicast route and none can be added on lo"
    fi
    read -r rmem_old </proc/sys/net/core/rmem_max
    if [ "$rmem_old" -lt 4194304 ]; then
        echo 4194304 >/proc/sys/net/core/rmem_max || bad "cannot raise net.core.rmem_max"
    else
        rmem_old=""
    fi
    url="udpm://239.255.76.67:$((20000 + $$ % 20000))?ttl=0"
    loop=(--asc "$scene/terrain.asc" --path "$scene/path.csv" --name hill-crater --t-max "${LOOP_T_S:-3}"
        --daemon "$GOV" --lcm-url "$url")
    log "reference (host, the daemon's frames over its candump FIFO): $(cat "$FIX/loop.ref.txt")"
    log "in process (host): $(cat "$FIX/loop.inproc.txt")"
    start_candump drive
    t0=$(now)
    timeout -k 5 90 "$B/fsa-drive" "${loop[@]}" --can-if "$IF" --daemon-log "$T/drive.gov" \
        --csv "$T/drive.can.csv" >"$T/drive.can.txt" 2>"$T/drive.can.err"
    rc=$?
    log "fsa-drive --daemon fsa-governor --lcm-url '$url' --can-if $IF --t-max ${LOOP_T_S:-3}: ran $(elapsed "$t0") s, exit $rc"
    stop_candump drive
    [ $route_added = 1 ] && ip route del 224.0.0.0/4 dev lo 2>/dev/null
    [ -n "$rmem_old" ] && echo "$rmem_old" >/proc/sys/net/core/rmem_max
    indent "$T/drive.can.txt"
    indent "$T/drive.can.err"
    indent "$T/drive.gov"
    cp "$T/drive.can.txt" "$T/drive.can.csv" "$T/drive.gov" "$RES/" 2>/dev/null
    load_drive "$T/drive.can.txt" DR
    load_drive "$FIX/loop.ref.txt" DRR
    expect "fsa-drive exit status" "$rc" == 0
    [ "${DR[link]:-}" = daemon-can ] || bad "link = ${DR[link]:-none}, expected daemon-can"
    expect "frames received on $IF (= ticks)" "${DR[frames_in]:-}" == "${DR[ticks]:-x}"
    expect "frames on $IF whose payload differs from the daemon's own candump log" "${DR[bus_mismatch]:-}" == 0
    mapfile -t caps <"$T/drive.cap"
    nk=${#caps[@]}
    log "candump -L $IF, first 3 of $nk cap frames: ${caps[*]:0:3}"
    expect "candump -L $IF: cap frames (= ticks)" "$nk" == "${DR[ticks]:-x}"
    expect "LCM messages lost" "${DR[lcm_lost]:-}" == 0
    expect "LCM messages rejected (the host's run: ${DRR[lcm_rejected]:-?})" "${DR[lcm_rejected]:-}" == "${DRR[lcm_rejected]:-x}"
    expect "receiver timeouts" "${DR[timeouts]:-}" == 0
    expect "bad frames" "${DR[bad_frames]:-}" == 0
    # Lock-step: the loop over the bus in the VM is the host's loop over the
    # FIFO, tick for tick (the same binaries; the VM's CPU model gives the
    # same floating point here: a libm picking other code on another host
    # would show as a difference).
    if [ -s "$T/drive.can.csv" ] && cmp -s "$T/drive.can.csv" "$FIX/loop.ref.csv"; then
        log "ok: the per-tick CSV is the host's reference run's, byte for byte ($(($(wc -l <"$T/drive.can.csv") - 1)) ticks)"
    else
        bad "the per-tick CSV differs from the host's reference run's: $(cmp "$T/drive.can.csv" "$FIX/loop.ref.csv" 2>&1)"
    fi
    for f in viol_model viol_exact lifted_wheels slid stops dist_m; do
        expect "$f (the host's reference run)" "${DR[$f]:-}" == "${DRR[$f]:-x}"
    done
}

run_daemon_checks() {
    local exe
    for exe in "$B/fsa-replay" "$B/fsa-scene-log"; do
        if [ ! -x "$exe" ]; then
            echo "== hil: daemon: FAILED: $exe not built (make all)"
            fail=$((fail + 1))
            failed+=(daemon)
            return
        fi
    done
    if [ -z "$FIX" ] || [ ! -s "$FIX/fixtures.ok" ]; then
        FIX=$T/fixtures
        echo "hil: making the daemon checks' fixtures in $FIX"
        if ! "$ROOT/tests/hil/fixtures.sh" "$B" "$FIX" "$IF"; then
            echo "== hil: daemon: FAILED: tests/hil/fixtures.sh"
            fail=$((fail + 1))
            failed+=(daemon)
            return
        fi
    fi
    set_bounds
    echo "hil: daemon fixtures in $FIX: $(cat "$FIX/fixtures.ok")"
    check daemon_replay
    check daemon_jitter
    check daemon_pose_cut
    check daemon_link_bounce
    check daemon_inject
    check daemon_ext_id
    check daemon_drive
}

# ---- main ---------------------------------------------------------------
echo "hil: mode ${FSA_HIL_MODE:-direct}, kernel $(uname -r), interface $IF, build $B"
for exe in "$MON" "$SND" "$(command -v candump)" "$(command -v cansend)" "$(command -v canplayer)" \
    "$(command -v ip)" "$(command -v tc)"; do
    if [ ! -x "$exe" ]; then
        echo "hil: FAIL: missing $exe (can-utils, iproute2, make hil)"
        echo "hil: 0 passed, 1 failed"
        exit 1
    fi
done
t_start=$(now)
check clean_bus
check canplayer
check inject
check link_bounce
check link_recreate
check tx_full
check rx_filter
if [ -x "$B/fsa-governor" ]; then
    run_daemon_checks
else
    echo "hil: $B/fsa-governor not built: no daemon checks registered"
fi
echo "hil: all checks took $(elapsed "$t_start") s"
if [ $skipped -gt 0 ]; then # a partial run never passes
    echo "hil: partial run: FSA_HIL_CHECKS='$ONLY' left out $skipped checks"
    fail=$((fail + 1))
    failed+=(partial-run)
fi
[ ${#failed[@]} -eq 0 ] || echo "hil: failed checks: ${failed[*]}"
echo "hil: $pass passed, $fail failed"
[ $fail -eq 0 ]
