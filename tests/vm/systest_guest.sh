#!/bin/sh
# systest_guest.sh — the guest side of vm_systemd, run by suspd-systest.service once the guest
# (systemd as PID 1, see init_systemd.sh) reaches multi-user.target. Walks a bench PC's life:
#   1. no card: dpkg -i the package, systemctl enable --now suspd refuses clearly, once;
#      bench.yaml on the simulated DAQ runs;
#   2. the card appears (comedi_test): udev gives it to iocard, systemd sees its device unit;
#      start reaches active only after READY=1; suspctl works for group suspd, not for others;
#      a reinstall (the upgrade path) while ARMED leaves the running daemon alone;
#   3. SIGKILL while ARMED: ExecStopPost puts the valve at safe, the restart comes back IDLE;
#   4. the same with an invalid gains file: safe, and the restart fails once, not in a loop;
#   5. a frozen loop (SIGSTOP): the watchdog kills and restarts it, the valve reads safe;
#   6. systemctl stop: a complete recording and the safe voltage;
#   7. a config error: fails once, no restart loop, the journal names file:line.
# Prints TAP-style "ok N - ..." lines and SUSPD-VM-RESULT rc=N (0: all passed), then powers off.
# The valve is read back through comedi_test's AO 3 -> AI 3 loopback (bench_emulator
# --read-valve); systest-bench.yaml's safe voltage (2 V) differs from the bias (5 V) that an
# armed controller drives at rest, so the read-back tells the two apart.
set -u
T=/opt/suspd-test
export PATH=$T:/usr/sbin:/usr/bin:/sbin:/bin
CFG=/etc/suspd/bench.yaml
SAFE=2.0
BIAS=5.0
n=0
bad=0

say() { echo "SUSPD-VM $*"; }
ok() { n=$((n + 1)); echo "ok $n - $*"; }
no() {
    n=$((n + 1))
    echo "not ok $n - $*"
    bad=1
    journalctl -u suspd -n 12 --no-pager -o short-monotonic | sed 's/^/SUSPD-VM journal: /'
}
# check DESCRIPTION CMD...: one test line from a command's status.
check() {
    d=$1
    shift
    if "$@"; then ok "$d"; else no "$d"; fi
}
finish() {
    if [ "$bad" -ne 0 ]; then
        say "the unit's journal (last 120 lines):"
        journalctl -u suspd --no-pager -o short-monotonic | tail -n 120 | sed 's/^/SUSPD-VM journal: /'
    fi
    echo "SUSPD-VM-RESULT rc=$bad"
    systemctl poweroff -ff
    exit "$bad"
}

prop() { systemctl show -p "$1" --value suspd; }
is_state() { [ "$(prop ActiveState)" = "$1" ]; }
is_sub() { [ "$(prop SubState)" = "$1" ]; }
# wait_until SECONDS CMD...: polls CMD every 0.1 s.
wait_until() {
    limit=$(($1 * 10))
    shift
    i=0
    until "$@"; do
        i=$((i + 1))
        [ "$i" -ge "$limit" ] && return 1
        sleep 0.1
    done
}
# The journal since mark(): every line, including systemd's own about the unit. A query that
# fails (no cursor) fails the check rather than passing a "not in the journal" one.
mark() {
    cursor=$(journalctl -n 1 --show-cursor --no-pager -q | sed -n 's/^-- cursor: //p')
    [ -n "$cursor" ] || say "no journal cursor"
}
since_mark() { [ -n "$cursor" ] && journalctl -u suspd --no-pager -o cat --after-cursor="$cursor" >/tmp/journal; }
journal_has() { since_mark && grep -q -- "$1" /tmp/journal; }
journal_lacks() { since_mark && ! grep -q -- "$1" /tmp/journal; }
journal_count_is() {
    since_mark || return 1
    c=$(grep -c -- "$2" /tmp/journal)
    [ "$c" = "$1" ] && return 0
    say "$c lines match '$2' since the mark, not $1:"
    sed 's/^/SUSPD-VM since mark: /' /tmp/journal
    return 1
}
as_op() { runuser -u op -- "$@"; }
status_state() { as_op suspctl status 2>/dev/null | tr -d ' \n' | sed -n 's/.*"state":"\([A-Z]*\)".*/\1/p'; }
is_status() { [ "$(status_state)" = "$1" ]; }
# The channel layout of systest-bench.yaml: valve on AO 3, the accelerometer's loopback AO 4.
valve() {
    bench_emulator --read-valve --valve-ch 3 --accel-ch 4 --device /dev/comedi0 2>/tmp/valve.err \
        | sed -n 's/.*"volts":\([-+0-9.eE]*\).*/\1/p'
    [ -s /tmp/valve.err ] && sed 's/^/SUSPD-VM bench_emulator: /' /tmp/valve.err >&2
    true
}
# valve_is VOLTS: the read-back within 10 mV (an LSB of +-10 V / 16 bit is 0.3 mV).
valve_is() {
    v=$(valve)
    say "valve reads ${v:-nothing} V (want $1)"
    [ -n "$v" ] && awk -v a="$v" -v b="$1" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 0.01) }'
}
restarts() { prop NRestarts; }
restarts_are() { [ "$(restarts)" = "$1" ]; }
restarts_at_most() { [ "$(restarts)" -le "$1" ]; }
# The main process exited 2 (bad input) and the unit is left failed.
failed_with_2() { [ "$(prop ExecMainStatus)" = 2 ] && is_state failed; }
arm() {
    as_op suspctl arm >/dev/null && wait_until 10 is_status ARMED
}

say "guest: $(uname -r), realtime=$(cat /sys/kernel/realtime 2>/dev/null || echo 0), pid 1 is $(cat /proc/1/comm)"

# ---- 1. No card yet.
check "dpkg -i suspd.deb succeeds (no network: the root holds its dependencies)" \
    dpkg -i "$T/suspd.deb"
# Nothing below can pass without the package: stop here rather than wait out every timeout.
[ "$bad" -eq 0 ] || { say "the package did not install (a Depends missing from make_rootfs.sh's list?)"; finish; }
check "the package created the system user suspd and the groups suspd and iocard" \
    sh -c 'id suspd && getent group suspd && getent group iocard >/dev/null'
check "systemd-analyze verify suspd.service passes" systemd-analyze verify suspd.service
# The exposure report (README quotes it): every line that is not a pass, and the score.
systemd-analyze security suspd.service 2>/dev/null | grep -v '✓' | sed 's/^/SUSPD-VM security: /'

check "the package left the service disabled and stopped" \
    sh -c '! systemctl is-enabled -q suspd && ! systemctl is-active -q suspd'

mark
systemctl enable --now suspd >/dev/null 2>&1
check "without the card, systemctl enable --now suspd fails" is_state failed
check "... with exit status 2 (bad input)" failed_with_2
check "... and no automatic restart" restarts_are 0
# Text only `suspd run` prints (safe-output, which follows it, names the device too).
check "... and the journal says the card /dev/comedi0 is missing" wait_until 5 journal_has "the DAQ card is missing: /dev/comedi0 does not exist (/etc/suspd/bench.yaml:"
check "... and how to switch to the simulated bench (daq.backend: sim)" journal_has "To run on the simulated bench instead"
check "the unit is enabled all the same" systemctl is-enabled -q suspd

cp "$CFG" /tmp/bench.yaml.orig
sed -i 's/^\(  backend:\) comedi/\1 sim/' "$CFG"
systemctl reset-failed suspd
systemctl start suspd
check "with bench.yaml on the simulated DAQ, suspd starts and is active" is_state active
sleep 2
check "... and stays active" is_state active
systemctl stop suspd
check "... and stops cleanly (inactive, not failed)" is_state inactive

# ---- 2. The card appears.
cp "$T/systest-bench.yaml" "$CFG"
cp "$T/systest-gains.yaml" /etc/suspd/gains/systest.yaml
useradd --no-create-home --groups suspd op
# The test waits for the restarts below: a longer RestartSec leaves room to read the valve
# between ExecStopPost and the new daemon (which writes the safe voltage itself on start).
mkdir -p /run/systemd/system/suspd.service.d
printf '[Service]\nRestartSec=5s\n' >/run/systemd/system/suspd.service.d/systest.conf
systemctl daemon-reload

insmod "$T/modules/comedi.ko" && insmod "$T/modules/comedi_test.ko"
wait_until 20 test -c /dev/comedi0
udevadm settle
check "udev gives /dev/comedi0 to group iocard, mode 0660" \
    sh -c '[ "$(stat -c %G:%a /dev/comedi0)" = iocard:660 ]'
check "systemd has the card's device unit (the udev rule tags it)" \
    sh -c '[ "$(systemctl show -p ActiveState --value dev-comedi0.device)" = active ]'
check "the card appearing starts the enabled service (a card late at boot)" wait_until 60 is_state active
check "... IDLE" wait_until 10 is_status IDLE
systemctl stop suspd

# Zeroing 150 samples at 100 Hz takes 1.5 s: long enough to see the unit still activating.
sed -i 's/^  zero_samples: 20$/  zero_samples: 150/' "$CFG"
systemctl start --no-block suspd
# Type=notify: systemd keeps the unit activating, the daemon running, until READY=1.
seen=0
i=0
while [ "$i" -lt 300 ]; do
    s=$(prop ActiveState)
    if [ "$s" = activating ] && [ "$(prop MainPID)" != 0 ]; then seen=$((seen + 1)); fi
    [ "$s" = active ] || [ "$s" = failed ] && break
    i=$((i + 1))
    sleep 0.05
done
say "seen activating with suspd running $seen times"
check "systemctl start: activating while suspd zeroes (before READY=1)" [ "$seen" -ge 2 ]
check "... then active" is_state active
check "suspctl status answers a member of group suspd: IDLE" is_status IDLE
check "suspctl status is refused to a user outside group suspd" \
    sh -c '! runuser -u nobody -- suspctl status >/dev/null 2>&1'
sed -i 's/^  zero_samples: 150$/  zero_samples: 20/' "$CFG"

check "suspctl arm: ARMED" arm
# Within a few seconds, not at the first read: right after the arm the valve was seen at
# 4.94 V on a loaded host (the loop's first armed ticks), then at the bias.
if wait_until 5 valve_is "$BIAS"; then
    ok "armed, the controller drives the valve away from safe (the bias)"
else
    no "armed, the controller drives the valve away from safe (the bias)"
    say "status while the valve is not at the bias: $(suspctl status 2>/dev/null | tr -d '\n')"
fi
pid=$(prop MainPID)
# --force-confold: keep the edited bench.yaml without asking (no terminal here).
check "a reinstall (dpkg's upgrade path) while ARMED succeeds" dpkg --force-confold -i "$T/suspd.deb"
check "... and leaves the package installed" \
    sh -c '[ "$(dpkg-query -W -f="\${Status}" suspd)" = "install ok installed" ]'
same_daemon_armed() { [ "$(prop MainPID)" = "$pid" ] && is_status ARMED; }
check "... and the daemon running and ARMED" same_daemon_armed

# ---- 3. SIGKILL while armed.
r0=$(restarts)
mark
systemctl kill -s KILL suspd
check "SIGKILL while ARMED: systemd runs ExecStopPost and waits to restart" wait_until 30 is_sub auto-restart
check "... the valve reads the safe voltage (ExecStopPost's safe-output)" valve_is "$SAFE"
check "... read before the restart: no new daemon has written it" is_sub auto-restart
check "... safe-output logged the write" wait_until 5 journal_has "wrote the safe voltage"
check "systemd restarts the daemon" wait_until 30 is_state active
check "... once" restarts_are $((r0 + 1))
check "... and it comes back IDLE" is_status IDLE
check "... never ARMED" journal_lacks "-> ARMED"

# ---- 4. The same with an invalid gains file on disk.
check "armed again" arm
cp /etc/suspd/gains/systest.yaml /tmp/gains.good
printf 'lambda: 10\neta: -20\nv1: 2\nv2: 2\nswitching: sat\nphi: 0.3\n' >/etc/suspd/gains/systest.yaml
r0=$(restarts)
mark
systemctl kill -s KILL suspd
check "SIGKILL with an invalid gains file: ExecStopPost still runs" wait_until 30 is_sub auto-restart
check "... the valve reads safe" valve_is "$SAFE"
check "... read before the restart" is_sub auto-restart
check "the restart refuses the gains and fails" wait_until 30 is_state failed
check "... naming the gains file and its line" wait_until 5 journal_has "gains/systest.yaml:2"
sleep 7
check "... once: no restart loop" restarts_are $((r0 + 1))
check "... exit status 2, left failed" failed_with_2
check "... never ARMED" journal_lacks "-> ARMED"
check "... and the valve still reads safe" valve_is "$SAFE"
cp /tmp/gains.good /etc/suspd/gains/systest.yaml
systemctl reset-failed suspd
systemctl start suspd
check "with the gains fixed, systemctl start: IDLE" is_status IDLE

# ---- 5. A frozen loop.
check "armed again" arm
r0=$(restarts)
mark
systemctl kill -s STOP --kill-whom=main suspd
check "SIGSTOP: the watchdog fires" wait_until 30 journal_has "Watchdog timeout"
check "... the process is killed and systemd waits to restart" wait_until 30 is_sub auto-restart
check "... the valve reads safe" valve_is "$SAFE"
check "... read before the restart" is_sub auto-restart
check "... and it is restarted" wait_until 30 is_state active
check "... IDLE" wait_until 10 is_status IDLE
check "... restarted once" restarts_are $((r0 + 1))

# ---- 6. systemctl stop with a recording.
REC=/var/lib/suspd/recordings/systest.rec
check "record start with an absolute path outside the recording directory is refused" \
    sh -c '! runuser -u op -- suspctl record start /tmp/elsewhere.rec >/dev/null 2>&1'
check "record start with a name that climbs out of it (../) is refused" \
    sh -c '! runuser -u op -- suspctl record start ../escape.rec >/dev/null 2>&1'
check "record start NAME: the recording goes under /var/lib/suspd/recordings" \
    sh -c "runuser -u op -- suspctl record start systest.rec | grep -q '$REC'"
check "armed while recording" arm
sleep 2
mark
systemctl stop suspd
check "systemctl stop: inactive, not failed" is_state inactive
check "... the valve reads safe" valve_is "$SAFE"
out=$(as_op recording_check "$REC")
say "recording: $out"
check "... the recording is complete and readable by group suspd" as_op recording_check "$REC"
check "a reinstall while stopped succeeds" dpkg --force-confold -i "$T/suspd.deb"
sleep 2
check "... and does not start the service (nor does the udev trigger it runs)" is_state inactive

# ---- 7. A config error.
line=$(grep -n '^  rate: ' "$CFG" | cut -d: -f1)
sed -i 's/^  rate: /  rtae: /' "$CFG"
r0=$(restarts)
mark
systemctl start suspd >/dev/null 2>&1
check "a config error: systemctl start fails" is_state failed
sleep 7
check "... once: exit status 2, left failed" failed_with_2
check "... no restart" restarts_at_most "$r0"
check "... the daemon ran (and exited) once" journal_count_is 1 "Main process exited"
check "... and the journal names $CFG:$line" wait_until 5 journal_has "$CFG:$line"

finish
