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
#   daemon        run_daemon_checks (below), when BUILD_DIR/fsa-governor exists
# The last line is "hil: N passed, N failed"; exit 0 only if none failed.
set -uo pipefail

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
# Few processes: under TCG every fork+exec over 9p costs tens of ms.
now() { echo "$EPOCHREALTIME"; }
elapsed() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }'; }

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

# expect DESC ACTUAL OP EXPECTED   (numeric; OP one of == != < <= > >=)
expect() {
    local desc=$1 a=$2 op=$3 e=$4 ok
    if [ -z "$a" ]; then
        bad "$desc: no value (expected $op $e)"
        return
    fi
    if [[ $a =~ ^-?[0-9]+$ && $e =~ ^-?[0-9]+$ ]]; then
        ok=$((a $op e))
    else
        ok=$(awk -v a="$a" -v e="$e" "BEGIN { print (a $op e) ? 1 : 0 }")
    fi
    if [ "$ok" = 1 ]; then
        log "ok: $desc = $a ($op $e)"
    else
        bad "$desc = $a, expected $op $e"
    fi
}

# wait_until TIMEOUT_S CMD...: poll every 0.1 s until CMD succeeds.
wait_until() {
    local n=$(($1 * 10))
    shift
    while ! "$@"; do
        n=$((n - 1))
        [ $n -gt 0 ] || return 1
        sleep 0.1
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
    wait_until 20 grep -q "listening" "$T/$name.mon" || bad "monitor $name did not start listening"
}

# Wait for a background process, give its exit status.
finish() {
    local rc
    wait "$1"
    rc=$?
    return $rc
}

# Rows of a monitor CSV with status ok after time T (epoch seconds).
rows_after() { awk -F, -v t="$2" 'NR > 1 && $1 > t && $8 == "ok" { n++ } END { print n + 0 }' "$1"; }
rows_ge() { [ "$(rows_after "$1" "$2")" -ge "$3" ]; }
# Rows of a monitor CSV, any status.
all_rows_ge() { [ $(($(wc -l <"$1") - 1)) -ge "$2" ]; }

show_monitor() { # NAME
    log "monitor ($1):"
    grep -v "^summary:" "$T/$1.mon" | sed 's/^/    /'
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

check() { # NAME: runs t_NAME
    local name=$1 t0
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
    "$MON" --log "$T/candump.log" --period-ms $PERIOD_MS >"$T/clean_log.mon" 2>&1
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

# ---- daemon checks (to be filled in by the fsa-governor work) ------------
# Called only when $B/fsa-governor exists. Intended: replay a scene log
# through fsa-governor with fsa-can-monitor checking that the caps on vcan0
# match the replay (monitor --out CSV vs the replay's caps), and cut the
# pose stream (caps must go to STOP with reason STALE_POSE within the pose
# age limit). Add each as a function t_NAME and register it with
# `check NAME` here; helpers above: start_monitor, finish, expect, mon/snd
# (load a summary into M / S), rows_after, wait_until, show_monitor,
# $T (scratch), $RES (kept results).
run_daemon_checks() {
    echo "hil: $B/fsa-governor found; run_daemon_checks has no checks yet"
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
if [ -x "$B/fsa-governor" ]; then
    run_daemon_checks
else
    echo "hil: $B/fsa-governor not built: no daemon checks registered"
fi
echo "hil: all checks took $(elapsed "$t_start") s"
[ ${#failed[@]} -eq 0 ] || echo "hil: failed checks: ${failed[*]}"
echo "hil: $pass passed, $fail failed"
[ $fail -eq 0 ]
