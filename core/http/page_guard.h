// PageGuard: who may use the labeling page (labeler/human_server.h), as Jupyter's server decides
// it: a token of 256 bits from the OS's random source, compared in constant time; the page's
// first load carries it in the URL (`/?token=...`) and gets it back as a cookie (HttpOnly,
// SameSite=Strict; the URL's token is then dropped by a redirect) whose name is the server's own
// (browsers keep cookies apart by host, not by port: the labeling page and the dashboard of one
// run, both on 127.0.0.1, would otherwise replace each other's), after which every request
// is authorised by the cookie (or by `Authorization: token ...`, for scripts), never by the
// URL; a POST must carry the page's own header (X-Requested-With: clrvis), which no other site's
// page can send here; a request whose Host is not this server's (localhost, 127.0.0.1, [::1],
// or the configured host) is refused, so a DNS-rebinding page cannot reach it. Every answer
// carries headers that forbid sniffing, framing and foreign content. Plain string logic, no
// HTTP library; immutable after construction, so any thread may use it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace clrvis {

class PageGuard {
 public:
  // `host`: the address the server is bound to (allowed as a Host besides the loopback names);
  // `cookie_name`: the server's own (CookieNameOf).
  PageGuard(std::string token, std::string host, std::string cookie_name = kCookieName);

  // 64 hex digits from getrandom(2).
  static StatusOr<std::string> NewToken();

  // Whether `candidate` is the token; its time depends on the lengths only.
  bool TokenIs(const std::string& candidate) const;
  // Whether a request with these headers ("" if absent) comes from someone holding the token.
  bool Authorised(const std::string& cookie_header, const std::string& authorization) const;
  // Whether a request's Host header names this server (any port).
  bool HostAllowed(const std::string& host_header) const;
  // Whether a POST carries the page's header.
  static bool FromThePage(const std::string& requested_with);

  // The Set-Cookie value that authorises the browser from now on.
  std::string SessionCookie() const;
  // The headers every answer carries.
  static const std::vector<std::pair<std::string, std::string>>& SecurityHeaders();

  static constexpr const char* kCookieName = "clrvis_token";
  // "clrvis_token_labeler_8765": a server's own cookie, by what it serves and its port
  static std::string CookieNameOf(const std::string& what, int port);
  const std::string& cookie_name() const { return cookie_name_; }
  static constexpr const char* kPageHeader = "X-Requested-With";
  static constexpr const char* kPageHeaderValue = "clrvis";

 private:
  std::string token_;
  std::string cookie_name_;
  std::vector<std::string> hosts_;  // lower case, without ports
};

// "http://HOST:PORT/" ([HOST] for an IPv6 address): a page's address without its token
std::string PageAddress(const std::string& host, int port);
// ... and with it, for the person's terminal only
inline std::string PageUrl(const std::string& host, int port, const std::string& token) {
  return PageAddress(host, port) + "?token=" + token;
}

// Whether `host` (an address to bind to) is a loopback one: nothing off the machine reaches it.
bool IsLoopbackHost(const std::string& host);

}  // namespace clrvis
