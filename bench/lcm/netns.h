// A private network namespace for programs that must use LCM's udpm://
// provider without touching the host's network (the shell equivalent is
// tests/cli/netns.sh).
//
// netns_enter() moves the calling process into a new network namespace
// (unshare(CLONE_NEWNET) as root; unshare(CLONE_NEWUSER | CLONE_NEWNET)
// otherwise, where unprivileged user namespaces are allowed), brings its
// loopback up with multicast on, and routes 224.0.0.0/4 to it. Only lo
// exists in there, so multicast cannot leave the machine whatever the TTL.
// Where the kernel gives the namespace its own net.core.rmem_max it is
// raised to 8 MB inside, for LCM's fragmented large messages (elsewhere
// the host's value applies; the udpm cases of 602 kB need about 2 MB).
//
// Call it while the process has one thread (a user namespace cannot be
// entered otherwise, and threads started before it stay outside): early in
// main, or from a static initialiser.
#ifndef AFM_BENCH_NETNS_H
#define AFM_BENCH_NETNS_H

#include <string>

namespace afm_lcm {

// Returns true inside a fresh namespace, set up as above. Returns false
// and sets *why (if not NULL) when namespaces are not permitted or the set
// up failed; the process is then in the namespace it started in, or in a
// fresh one whose loopback could not be set up (no network at all).
bool netns_enter(std::string *why);

} // namespace afm_lcm

#endif
