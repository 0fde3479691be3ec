#!/usr/bin/env bash
# The per-test X server runner (cmake/segrc_with_own_xvfb), as the suite meets it on a busy
# machine: several tests start their servers at the same moment while another program's Xvfb is
# running, and that program stops its server while the tests still draw. Every test must draw
# on a server of its own, distinct from the others and from the other program's, and succeed;
# the runner must return the command's exit status and leave no server or lock file behind.
#
#   TestOwnXvfb.sh RUNNER XVFB PROBE [PROBE_ARG...]     (PROBE: a program that draws in a window)
set -uo pipefail
runner="$1" xvfb="$2"
shift 2
work=$(mktemp -d "${TMPDIR:-/tmp}/segrc-own-xvfb-test.XXXXXX")
foreign=""
cleanup() {
  [[ -n "$foreign" ]] && kill $foreign 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

# Other programs' servers. Their lock files are removed, as when such a program runs in its own
# /tmp (a sandbox): only the socket, which Linux also keeps in the abstract namespace, shows the
# display is taken. One is on :99, where `xvfb-run -a` starts looking, one on the first free
# display, where Xvfb itself starts looking.
start_foreign() {
  "$xvfb" "$@" -nolisten tcp 3>"$work/foreign" >/dev/null 2>&1 &
  foreign="$foreign $!"
}
[[ -e /tmp/.X99-lock ]] || { start_foreign :99; foreign_displays=":99"; }
start_foreign -displayfd 3
for _ in $(seq 100); do [[ -s "$work/foreign" ]] && break; sleep 0.1; done
foreign_displays="${foreign_displays:-} :$(head -n 1 "$work/foreign")"
sleep 0.5
for display in $foreign_displays; do rm -f "/tmp/.X${display#:}-lock"; done

# Four tests at once; each waits a moment so that the other program's server stops while they run.
for i in 1 2 3 4; do
  "$runner" bash -c 'echo "$DISPLAY" > "$0"; sleep 2; exec "$@"' "$work/display.$i" "$@" \
    >"$work/log.$i" 2>&1 &
  pids[$i]=$!
done
sleep 1
kill $foreign 2>/dev/null
wait $foreign 2>/dev/null
foreign=""

for i in 1 2 3 4; do
  wait "${pids[$i]}" || { cat "$work/log.$i" >&2; fail "test $i failed under its own server"; }
done
displays=$(cat "$work"/display.* | sort)
[[ $(echo "$displays" | wc -l) -eq 4 ]] || fail "not every test reported a display: $displays"
[[ $(echo "$displays" | sort -u | wc -l) -eq 4 ]] || fail "two tests shared a server: $displays"
for display in $foreign_displays; do
  echo "$displays" | grep -qx -- "$display" && fail "a test used another program's server $display"
done

# The runner returns the command's status and stops its server.
"$runner" bash -c 'echo "$DISPLAY" > "$0"; exit 3' "$work/display.status"
status=$?
[[ $status -eq 3 ]] || fail "the runner returned $status for a command that exited with 3"
for file in "$work"/display.*; do
  number=$(tr -d ':' <"$file")
  [[ -e "/tmp/.X${number}-lock" ]] && fail "the server on :$number was left running"
done
echo "every test drew on its own X server: $(echo $displays)"
