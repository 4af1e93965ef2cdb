// A private network namespace: see netns.h.
#include "netns.h"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

namespace afm_lcm {
namespace {

bool fail(std::string *why, const std::string &what) {
    if (why)
        *why = what + ": " + std::strerror(errno);
    return false;
}

// Writes s to a /proc file, for the user namespace's id maps.
bool write_file(const char *path, const std::string &s) {
    int fd = open(path, O_WRONLY | O_CLOEXEC);
    if (fd < 0)
        return false;
    bool ok = write(fd, s.data(), s.size()) == ssize_t(s.size());
    close(fd);
    return ok;
}

} // namespace

bool netns_enter(std::string *why) {
    const uid_t uid = geteuid();
    const gid_t gid = getegid();
    if (uid == 0) {
        if (unshare(CLONE_NEWNET) != 0)
            return fail(why, "unshare(CLONE_NEWNET)");
    } else {
        if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0)
            return fail(why, "unshare(CLONE_NEWUSER | CLONE_NEWNET)");
        // Map ourselves to root in the new user namespace (as unshare -r):
        // not needed for the capabilities, but it keeps file ownership sane.
        write_file("/proc/self/setgroups", "deny");
        write_file("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1\n");
        write_file("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1\n");
    }

    int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return fail(why, "socket");
    struct ifreq ifr;
    std::memset(&ifr, 0, sizeof ifr);
    std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) {
        close(fd);
        return fail(why, "SIOCGIFFLAGS lo");
    }
    ifr.ifr_flags = short(ifr.ifr_flags | IFF_UP | IFF_MULTICAST);
    if (ioctl(fd, SIOCSIFFLAGS, &ifr) != 0) {
        close(fd);
        return fail(why, "SIOCSIFFLAGS lo up multicast");
    }

    // route add -net 224.0.0.0 netmask 240.0.0.0 dev lo
    struct rtentry rt;
    std::memset(&rt, 0, sizeof rt);
    auto *dst = reinterpret_cast<struct sockaddr_in *>(&rt.rt_dst);
    auto *mask = reinterpret_cast<struct sockaddr_in *>(&rt.rt_genmask);
    auto *gw = reinterpret_cast<struct sockaddr_in *>(&rt.rt_gateway);
    dst->sin_family = mask->sin_family = gw->sin_family = AF_INET;
    dst->sin_addr.s_addr = htonl(0xE0000000u);
    mask->sin_addr.s_addr = htonl(0xF0000000u);
    char dev[] = "lo";
    rt.rt_dev = dev;
    rt.rt_flags = RTF_UP;
    if (ioctl(fd, SIOCADDRT, &rt) != 0 && errno != EEXIST) {
        close(fd);
        return fail(why, "SIOCADDRT 224.0.0.0/4 dev lo");
    }
    close(fd);

    // LCM fragments messages above 64 kB; Linux's default receive buffer
    // (208 kB) loses a scan-sized burst. Raise rmem_max where it is this
    // namespace's own: a kernel that keeps it global shows it read-only
    // (0444) inside a namespace, so the host's is never written.
    if (access("/proc/sys/net/core/rmem_max", W_OK) == 0)
        write_file("/proc/sys/net/core/rmem_max", "8388608\n");
    return true;
}

} // namespace afm_lcm
