#!/usr/bin/env bash
# Runs a command inside a private network namespace, for end-to-end tests
# over LCM's udpm:// that must never touch the host's network:
#
#   tests/cli/netns.sh COMMAND [ARGS...]
#
# The namespace has only a loopback, brought up with multicast on and
# 224.0.0.0/4 routed to it, so udpm:// (default group 239.255.76.67) works
# between processes inside it and cannot reach anything outside, whatever
# the TTL. Where the kernel gives the namespace its own net.core.rmem_max
# it is raised to 8 MB inside, for LCM's large messages. Everything COMMAND starts shares the namespace; it disappears
# when the last of them exits.
#
# As root it uses `unshare -n`; otherwise `unshare -rn` (a user namespace
# mapping the caller to root, where the kernel allows unprivileged user
# namespaces). Exit status: COMMAND's, or 77 (the tests' "skipped") when
# no namespace can be made here, with the reason on the last line.
#
# Safety: inside, before configuring anything, it checks that its network
# namespace differs from the one it started in; if not, it stops (exit 1)
# rather than add a route to the host.
set -u

if [ "${AFM_NETNS_STAGE:-}" = inside ]; then
  here=$(readlink /proc/self/ns/net)
  if [ -z "$here" ] || [ -z "${AFM_NETNS_OUTER:-}" ] || [ "$here" = "$AFM_NETNS_OUTER" ]; then
    echo "netns.sh: not in a private network namespace ($here); refusing to configure it" >&2
    exit 1
  fi
  unset AFM_NETNS_STAGE AFM_NETNS_OUTER
  ip=$(command -v ip || echo /usr/sbin/ip)
  "$ip" link set lo up multicast on || { echo "netns.sh: cannot bring lo up in the namespace"; exit 77; }
  "$ip" route add 224.0.0.0/4 dev lo || { echo "netns.sh: cannot route multicast to lo in the namespace"; exit 77; }
  # LCM fragments messages above 64 kB, and a receive buffer of Linux's
  # default 208 kB loses a scan-sized burst. Raise net.core.rmem_max to
  # 8 MB where it is this namespace's own: a kernel that keeps it global
  # shows it read-only (0444) inside a namespace, so the host's is never
  # written.
  f=/proc/sys/net/core/rmem_max
  if [ -w "$f" ] && [ "$(cat "$f")" -lt 8388608 ]; then { echo 8388608 > "$f"; } 2>/dev/null || true; fi
  export AFM_NETNS=1
  exec "$@"
fi

if [ $# -eq 0 ]; then
  echo "usage: tests/cli/netns.sh COMMAND [ARGS...]" >&2
  exit 2
fi
if ! command -v unshare >/dev/null 2>&1; then
  echo "netns.sh: unshare (util-linux) not found: no private network namespace"
  exit 77
fi
if ! command -v ip >/dev/null 2>&1 && [ ! -x /usr/sbin/ip ]; then
  echo "netns.sh: ip (iproute2) not found: cannot configure a network namespace"
  exit 77
fi
if [ "$(id -u)" -eq 0 ]; then flags=-n; else flags=-rn; fi
if ! err=$(unshare $flags true 2>&1); then
  echo "netns.sh: network namespaces are not permitted here (unshare $flags: $err)"
  exit 77
fi
AFM_NETNS_STAGE=inside AFM_NETNS_OUTER=$(readlink /proc/self/ns/net) exec unshare $flags bash "$0" "$@"
