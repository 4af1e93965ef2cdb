#!/usr/bin/env bash
# The end-to-end harness: tests/cli/netns.sh gives a private network
# namespace in which two processes talk LCM over udpm:// (afm-lcm-echo serve
# and ping), small messages and a scan-sized one of many fragments. Skips
# (77) where namespaces are not permitted.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${AFM_BUILD:-build}
echo_bin=$build/tests/afm-lcm-echo
[ -x "$echo_bin" ] || { echo "$echo_bin not built"; exit 1; }

"$echo_bin" --help | grep "usage: afm-lcm-echo" >/dev/null

if [ "${AFM_NETNS:-}" != 1 ]; then
  exec "$here/netns.sh" bash "$0" "$@"
fi

# Inside the namespace from here on.
links=$(ip -o link show | awk -F': ' '{print $2}' | tr '\n' ' ')
[ "$links" = "lo " ] || { echo "expected only lo in the namespace, got: $links"; exit 1; }
ip route show 224.0.0.0/4 | grep -q "dev lo" || { echo "no multicast route to lo"; exit 1; }

tmp=$(mktemp -d)
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
"$echo_bin" --url "$url" serve >"$tmp/serve.log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true; rm -rf "$tmp"' EXIT

"$echo_bin" --url "$url" --count 200 --bytes 128 ping | tee "$tmp/small.txt"
grep -q "^200 of 200 answered, 128 bytes out, 128 bytes back" "$tmp/small.txt"
# 602000 bytes: a 50 k-point scan_t, ~10 udpm fragments each way. It needs
# a receive buffer above Linux's default, which netns.sh raises where the
# kernel lets a namespace have its own (net.core.rmem_max).
rmem=$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo 0)
large=0
if [ "$rmem" -ge 2097152 ]; then
  "$echo_bin" --url "$url" --count 20 --bytes 602000 --timeout-ms 3000 ping | tee "$tmp/large.txt"
  grep -q "^20 of 20 answered, 602000 bytes out, 602000 bytes back" "$tmp/large.txt"
  large=20
else
  echo "net.core.rmem_max is $rmem here and cannot be raised: the 602 kB case is not run"
fi

kill -TERM "$server"
wait "$server" || { echo "echo server failed:"; cat "$tmp/serve.log"; exit 1; }
grep -q "^serving AFM_ECHO_PING -> AFM_ECHO_PONG" "$tmp/serve.log"
answered=$(sed -n 's/^answered //p' "$tmp/serve.log")
want=$((200 + large))
[ "${answered:-0}" -ge "$want" ] || { echo "server answered ${answered:-0}, expected >= $want"; cat "$tmp/serve.log"; exit 1; }

# The same pair of programs over memq:// in one process, for contrast.
"$echo_bin" --url memq:// --count 100 --bytes 128 --reply-bytes 4096 self | tee "$tmp/memq.txt"
grep -q "^100 of 100 answered, 128 bytes out, 4096 bytes back" "$tmp/memq.txt"
echo "udpm:// round trips inside a private network namespace: ok"
