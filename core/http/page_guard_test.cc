// PageGuard: new tokens are 256 random bits in hex, each different; only the exact token
// passes (cookie or Authorization header; other cookies beside it do not matter); Host must be
// this server's (loopback names or the configured host, any port); a POST needs the page's
// header; the cookie is HttpOnly and SameSite=Strict; the security headers are there.
#include "core/http/page_guard.h"

#include <gtest/gtest.h>

#include <set>

namespace clrvis {
namespace {

const std::string kToken(64, 'a');

TEST(PageGuardTest, NewTokensAre256RandomBits) {
  std::set<std::string> seen;
  for (int k = 0; k < 100; ++k) {
    auto token = PageGuard::NewToken();
    ASSERT_TRUE(token.ok());
    EXPECT_EQ(token->size(), 64u);
    EXPECT_EQ(token->find_first_not_of("0123456789abcdef"), std::string::npos);
    seen.insert(*token);
  }
  EXPECT_EQ(seen.size(), 100u);
}

TEST(PageGuardTest, OnlyTheExactTokenPasses) {
  const PageGuard guard(kToken, "127.0.0.1");
  EXPECT_TRUE(guard.TokenIs(kToken));
  for (const std::string& wrong : {std::string(), std::string(63, 'a'), std::string(65, 'a'),
                                   std::string(63, 'a') + "b", "A" + std::string(63, 'a')}) {
    EXPECT_FALSE(guard.TokenIs(wrong)) << wrong;
  }
  EXPECT_TRUE(guard.Authorised("clrvis_token=" + kToken, ""));
  EXPECT_TRUE(guard.Authorised("theme=dark; clrvis_token=" + kToken + "; lang=en", ""));
  EXPECT_TRUE(guard.Authorised("", "token " + kToken));
  EXPECT_TRUE(guard.Authorised("", "Token  " + kToken + " "));
  EXPECT_FALSE(guard.Authorised("", ""));
  EXPECT_FALSE(guard.Authorised("clrvis_token=" + kToken + "x", ""));
  EXPECT_FALSE(guard.Authorised("other_token=" + kToken, ""));
  EXPECT_FALSE(guard.Authorised("", "Bearer " + kToken));
  EXPECT_FALSE(guard.Authorised("", kToken));
  // an empty token (never made by the server) lets nothing through
  const PageGuard empty("", "127.0.0.1");
  EXPECT_FALSE(empty.TokenIs(""));
  EXPECT_FALSE(empty.Authorised("clrvis_token=", "token "));
}

TEST(PageGuardTest, OnlyThisServersHostPasses) {
  const PageGuard loopback(kToken, "127.0.0.1");
  for (const char* host :
       {"127.0.0.1:8765", "localhost:8765", "LOCALHOST", "[::1]:8765", "127.0.0.1"}) {
    EXPECT_TRUE(loopback.HostAllowed(host)) << host;
  }
  // DNS rebinding: the attacker's name resolves to 127.0.0.1, the browser sends that name
  for (const char* host : {"evil.example:8765", "127.0.0.1.evil.example", "", "10.0.0.2:8765",
                           "[::2]:8765", "localhost.:8765"}) {
    EXPECT_FALSE(loopback.HostAllowed(host)) << host;
  }
  const PageGuard lan(kToken, "10.0.0.2");
  EXPECT_TRUE(lan.HostAllowed("10.0.0.2:8765"));
  EXPECT_FALSE(lan.HostAllowed("10.0.0.3:8765"));
  const PageGuard v6(kToken, "fe80::1");
  EXPECT_TRUE(v6.HostAllowed("[fe80::1]:8765"));
  const PageGuard any(kToken, "0.0.0.0");  // bound everywhere: still only names it knows
  EXPECT_FALSE(any.HostAllowed("0.0.0.0:8765"));
  EXPECT_FALSE(any.HostAllowed("evil.example"));
}

TEST(PageGuardTest, EachServerHasACookieOfItsOwn) {
  // the labeling page and the dashboard of one run, both on 127.0.0.1: a browser sends both
  // cookies to both, and neither may shadow the other
  const PageGuard page("a" + kToken.substr(1), "127.0.0.1",
                       PageGuard::CookieNameOf("labeler", 8765));
  const PageGuard dashboard(kToken, "127.0.0.1", PageGuard::CookieNameOf("dashboard", 8766));
  EXPECT_EQ(page.cookie_name(), "clrvis_token_labeler_8765");
  const std::string page_cookie = page.SessionCookie().substr(0, page.SessionCookie().find(';'));
  const std::string dashboard_cookie =
      dashboard.SessionCookie().substr(0, dashboard.SessionCookie().find(';'));
  EXPECT_EQ(dashboard_cookie, "clrvis_token_dashboard_8766=" + kToken);
  const std::string both = page_cookie + "; " + dashboard_cookie;
  EXPECT_TRUE(page.Authorised(both, ""));
  EXPECT_TRUE(dashboard.Authorised(both, ""));
  EXPECT_FALSE(page.Authorised(dashboard_cookie, ""));
  EXPECT_FALSE(dashboard.Authorised("clrvis_token=" + kToken, ""));  // another server's name
}

TEST(PageGuardTest, CookieHeadersAndThePagesHeader) {
  const PageGuard guard(kToken, "127.0.0.1");
  const std::string cookie = guard.SessionCookie();
  EXPECT_EQ(cookie.rfind("clrvis_token=" + kToken + ";", 0), 0u);
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  EXPECT_NE(cookie.find("Path=/"), std::string::npos);
  EXPECT_TRUE(PageGuard::FromThePage("clrvis"));
  EXPECT_FALSE(PageGuard::FromThePage(""));
  EXPECT_FALSE(PageGuard::FromThePage("XMLHttpRequest"));
  std::set<std::string> names;
  for (const auto& [name, value] : PageGuard::SecurityHeaders()) names.insert(name);
  for (const char* name : {"X-Content-Type-Options", "X-Frame-Options", "Content-Security-Policy",
                           "Referrer-Policy"}) {
    EXPECT_EQ(names.count(name), 1u) << name;
  }
  EXPECT_TRUE(IsLoopbackHost("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackHost("::1"));
  EXPECT_TRUE(IsLoopbackHost("localhost"));
  EXPECT_FALSE(IsLoopbackHost("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackHost("10.0.0.2"));
}

}  // namespace
}  // namespace clrvis
