#include "core/http/page_guard.h"

#include <sys/random.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

namespace clrvis {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

// "name" of a Host header: "[::1]:8765" -> "[::1]", "localhost:8765" -> "localhost"
std::string HostName(const std::string& header) {
  const std::string h = Lower(Trim(header));
  if (!h.empty() && h[0] == '[') {
    const size_t close = h.find(']');
    return close == std::string::npos ? "" : h.substr(0, close + 1);
  }
  return h.substr(0, h.find(':'));
}

}  // namespace

PageGuard::PageGuard(std::string token, std::string host, std::string cookie_name)
    : token_(std::move(token)), cookie_name_(std::move(cookie_name)) {
  hosts_ = {"localhost", "127.0.0.1", "[::1]"};
  std::string own = Lower(host);
  if (own.find(':') != std::string::npos && own[0] != '[') own = "[" + own + "]";  // IPv6
  if (!own.empty() && own != "0.0.0.0" && own != "[::]") hosts_.push_back(own);
}

StatusOr<std::string> PageGuard::NewToken() {
  unsigned char bytes[32];
  size_t got = 0;
  while (got < sizeof(bytes)) {
    const ssize_t n = ::getrandom(bytes + got, sizeof(bytes) - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Unavailable(std::string("getrandom: ") + std::strerror(errno));
    got += static_cast<size_t>(n);
  }
  static const char kHex[] = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) {
    token += kHex[b >> 4];
    token += kHex[b & 15];
  }
  return token;
}

bool PageGuard::TokenIs(const std::string& candidate) const {
  if (candidate.size() != token_.size() || token_.empty()) return false;
  unsigned char differ = 0;
  for (size_t i = 0; i < token_.size(); ++i) {
    differ |= static_cast<unsigned char>(candidate[i] ^ token_[i]);
  }
  return differ == 0;
}

bool PageGuard::Authorised(const std::string& cookie_header,
                           const std::string& authorization) const {
  const std::string scheme = "token ";
  if (authorization.size() > scheme.size() &&
      Lower(authorization.substr(0, scheme.size())) == scheme &&
      TokenIs(Trim(authorization.substr(scheme.size())))) {
    return true;
  }
  // "a=1; clrvis_token=...; b=2"
  size_t at = 0;
  bool ok = false;
  while (at <= cookie_header.size()) {
    const size_t end = std::min(cookie_header.find(';', at), cookie_header.size());
    const std::string pair = Trim(cookie_header.substr(at, end - at));
    const size_t eq = pair.find('=');
    if (eq != std::string::npos && pair.substr(0, eq) == cookie_name_) {
      ok = TokenIs(pair.substr(eq + 1)) || ok;  // every such cookie is looked at
    }
    at = end + 1;
  }
  return ok;
}

bool PageGuard::HostAllowed(const std::string& host_header) const {
  const std::string name = HostName(host_header);
  return std::find(hosts_.begin(), hosts_.end(), name) != hosts_.end();
}

bool PageGuard::FromThePage(const std::string& requested_with) {
  return Trim(requested_with) == kPageHeaderValue;
}

std::string PageGuard::SessionCookie() const {
  return cookie_name_ + "=" + token_ + "; Path=/; HttpOnly; SameSite=Strict";
}

std::string PageGuard::CookieNameOf(const std::string& what, int port) {
  return std::string(kCookieName) + "_" + what + "_" + std::to_string(port);
}

const std::vector<std::pair<std::string, std::string>>& PageGuard::SecurityHeaders() {
  static const std::vector<std::pair<std::string, std::string>> headers = {
      {"X-Content-Type-Options", "nosniff"},
      {"X-Frame-Options", "DENY"},
      {"Referrer-Policy", "no-referrer"},
      // regl (the map's WebGL) compiles its draw commands with `new Function`: 'unsafe-eval';
      // no inline script, nothing from another origin
      {"Content-Security-Policy",
       "default-src 'self'; script-src 'self' 'unsafe-eval'; img-src 'self' data:; "
       "frame-ancestors 'none'; base-uri 'none'; form-action 'none'"},
  };
  return headers;
}

bool IsLoopbackHost(const std::string& host) {
  const std::string h = Lower(host);
  return h == "localhost" || h == "::1" || h == "[::1]" || h.rfind("127.", 0) == 0;
}

std::string PageAddress(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port) + "/";
}

}  // namespace clrvis
