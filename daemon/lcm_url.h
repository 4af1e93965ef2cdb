// LCM URLs for afmd and its clients.
#ifndef AFMD_LCM_URL_H
#define AFMD_LCM_URL_H

#include <cstdlib>
#include <string>

namespace afmd {

// The URL with a receive buffer of `bytes` for udpm:// ("" is LCM's
// default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0): the kernel's default (~200 kB) drops a scan near 1 MB, and a
// burst of replies. Other providers, a URL that sets recv_buf_size itself,
// or bytes <= 0 leave it as it is. The kernel caps the buffer at
// net.core.rmem_max.
inline std::string url_with_buffer(const std::string &url, int bytes) {
    const char *env = std::getenv("LCM_DEFAULT_URL");
    const std::string u = !url.empty() ? url : env && *env ? env : "udpm://239.255.76.67:7667?ttl=0";
    if (u.rfind("udpm://", 0) != 0 || bytes <= 0 || u.find("recv_buf_size=") != std::string::npos)
        return u;
    return u + (u.find('?') == std::string::npos ? "?" : "&") + "recv_buf_size=" + std::to_string(bytes);
}

} // namespace afmd

#endif
