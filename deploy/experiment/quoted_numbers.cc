#include "deploy/experiment/quoted_numbers.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <utility>

#include "deploy/experiment/results_tables.h"

namespace clrvis::cli {
namespace {

constexpr const char* kUncheckedBegin = "<!-- clrvis unchecked:";
constexpr const char* kUncheckedEnd = "<!-- /clrvis unchecked -->";

// a number as written: its bound ("", "<= ", "> "), its value and its decimals
struct Written {
  std::string bound;
  double value = 0;
  int decimals = 0;
};

// "mean ± s.e." (2 numbers) or "value [low, high]" (3)
struct Quote {
  size_t at = 0;
  std::string text;
  std::vector<Written> numbers;
};

Written Parse(const std::string& bound, const std::string& number) {
  Written w;
  w.bound = bound;
  w.value = std::strtod(number.c_str(), nullptr);
  const size_t dot = number.find('.');
  w.decimals = dot == std::string::npos ? 0 : static_cast<int>(number.size() - dot - 1);
  return w;
}

// every quote of both forms in text[from, to)
std::vector<Quote> QuotesIn(const std::string& text, size_t from, size_t to) {
  static const std::string n = "(-?[0-9]+(?:\\.[0-9]+)?)x?";
  static const std::string b = "(<= |> )?";
  static const std::regex interval(b + n + " \\[" + b + n + ", " + b + n + "\\]");
  static const std::regex pm(n + " ± " + n);
  // "p = 0.35", not inside a word ("step = 1")
  static const std::regex p_value("(?:^|[^A-Za-z0-9_])(p = ([01](?:\\.[0-9]+)?))");
  std::vector<Quote> quotes;
  const auto begin = text.begin() + static_cast<std::ptrdiff_t>(from);
  const auto end = text.begin() + static_cast<std::ptrdiff_t>(to);
  for (std::sregex_iterator m(begin, end, interval), none; m != none; ++m) {
    Quote q{from + static_cast<size_t>(m->position()), m->str(), {}};
    for (int k = 0; k < 3; ++k) q.numbers.push_back(Parse((*m)[1 + 2 * k], (*m)[2 + 2 * k]));
    quotes.push_back(std::move(q));
  }
  for (std::sregex_iterator m(begin, end, pm), none; m != none; ++m) {
    Quote q{from + static_cast<size_t>(m->position()), m->str(), {}};
    for (int k = 0; k < 2; ++k) q.numbers.push_back(Parse("", (*m)[1 + k]));
    quotes.push_back(std::move(q));
  }
  for (std::sregex_iterator m(begin, end, p_value), none; m != none; ++m) {
    Quote q{from + static_cast<size_t>(m->position(1)), m->str(1), {Parse("", (*m)[2])}};
    quotes.push_back(std::move(q));
  }
  return quotes;
}

std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (size_t k = 1; k < row.size(); ++k) {
    if (row[k] != '|') {
      cell += row[k];
      continue;
    }
    const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    cell.clear();
  }
  return cells;
}

// the p values of the tables in text[from, to): the cells of every column whose heading has the
// word "p" ("paired p", "p (rises)", "signed-rank p"), as one-number quotes
std::vector<Quote> PValuesIn(const std::string& text, size_t from, size_t to) {
  static const std::regex p_word("(^|[ (])p($|[ )])");
  std::vector<Quote> values;
  std::vector<bool> p_column;
  std::string previous;
  for (size_t at = from; at < to;) {
    const size_t eol = std::min(to, text.find('\n', at));
    const std::string line = text.substr(at, eol - at);
    if (line.rfind("|---", 0) == 0) {
      p_column.clear();
      for (const std::string& heading : Cells(previous)) {
        p_column.push_back(std::regex_search(heading, p_word));
      }
    } else if (line.rfind("|", 0) == 0 && !p_column.empty()) {
      const std::vector<std::string> cells = Cells(line);
      for (size_t c = 0; c < cells.size() && c < p_column.size(); ++c) {
        char* end = nullptr;
        std::strtod(cells[c].c_str(), &end);
        if (p_column[c] && !cells[c].empty() && *end == '\0') {
          values.push_back({at, cells[c], {Parse("", cells[c])}});
        }
      }
    } else {
      p_column.clear();
    }
    previous = line;
    at = eol + 1;
  }
  return values;
}

// the prose's number is the table's, rounded as the prose writes it
bool Rounds(const Written& prose, const Written& table) {
  return prose.bound == table.bound &&
         std::abs(prose.value - table.value) <= 0.5 * std::pow(10.0, -prose.decimals) + 1e-9;
}

bool Quotes(const Quote& prose, const Quote& table) {
  if (prose.numbers.size() != table.numbers.size()) return false;
  for (size_t k = 0; k < prose.numbers.size(); ++k) {
    if (!Rounds(prose.numbers[k], table.numbers[k])) return false;
  }
  return true;
}

// the quotes of the tables in text[span)
std::vector<Quote> TablesIn(const std::string& text, std::pair<size_t, size_t> span) {
  std::vector<Quote> tables = QuotesIn(text, span.first, span.second);
  for (Quote& p : PValuesIn(text, span.first, span.second)) tables.push_back(std::move(p));
  return tables;
}

// the quotes of `readme`'s prose (outside `block`, which may be {npos, npos}, and outside the
// unchecked regions) that none of `tables` rounds to
StatusOr<std::vector<UnquotedNumber>> Unquoted(const std::string& readme,
                                               std::pair<size_t, size_t> block,
                                               const std::vector<Quote>& tables) {
  // the prose: outside the block and the unchecked regions
  std::vector<std::pair<size_t, size_t>> prose;
  size_t from = 0;
  auto line_of = [&readme](size_t at) {
    return "line " +
           std::to_string(1 + std::count(readme.begin(),
                                         readme.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  };
  for (size_t at = readme.find(kUncheckedBegin); at != std::string::npos;
       at = readme.find(kUncheckedBegin, at + 1)) {
    const size_t reason_end = readme.find("-->", at);
    const size_t end = readme.find(kUncheckedEnd, at);
    const size_t next = readme.find(kUncheckedBegin, at + 1);
    if (reason_end == std::string::npos || end == std::string::npos ||
        (next != std::string::npos && next < end)) {
      return InvalidArgument(line_of(at) + ": an unchecked region without its '" +
                             std::string(kUncheckedEnd) + "' (or one inside another)");
    }
    const std::string reason = readme.substr(at + std::string(kUncheckedBegin).size(),
                                             reason_end - at - std::string(kUncheckedBegin).size());
    if (reason.find_first_not_of(" \n") == std::string::npos) {
      return InvalidArgument(line_of(at) +
                             ": an unchecked region must say where its numbers "
                             "come from");
    }
    if (at < block.second && end > block.first) {
      return InvalidArgument(line_of(at) + ": an unchecked region across the generated tables");
    }
    if (at < from) return InvalidArgument(line_of(at) + ": unchecked regions out of order");
    prose.emplace_back(from, at);
    from = end + std::string(kUncheckedEnd).size();
  }
  if (readme.find(kUncheckedEnd, from) != std::string::npos) {
    return InvalidArgument(line_of(readme.find(kUncheckedEnd, from)) + ": a '" +
                           std::string(kUncheckedEnd) + "' without its beginning");
  }
  prose.emplace_back(from, readme.size());
  std::vector<Quote> written;
  for (const auto& [a, b] : prose) {
    // the generated block is not prose
    if (a < block.first && b > block.second) {
      for (auto& q : QuotesIn(readme, a, block.first)) written.push_back(std::move(q));
      for (auto& q : QuotesIn(readme, block.second, b)) written.push_back(std::move(q));
    } else {
      for (auto& q : QuotesIn(readme, a, b)) written.push_back(std::move(q));
    }
  }
  std::sort(written.begin(), written.end(),
            [](const Quote& x, const Quote& y) { return x.at < y.at; });
  std::vector<UnquotedNumber> unquoted;
  for (const Quote& q : written) {
    bool found = false;
    for (const Quote& t : tables) found = found || Quotes(q, t);
    if (!found) {
      unquoted.push_back(
          {static_cast<size_t>(1 + std::count(readme.begin(),
                                              readme.begin() + static_cast<std::ptrdiff_t>(q.at),
                                              '\n')),
           q.text});
    }
  }
  return unquoted;
}

}  // namespace

StatusOr<std::vector<UnquotedNumber>> UnquotedNumbers(const std::string& readme) {
  CLRVIS_ASSIGN_OR_RETURN(const auto block, TablesBlockSpan(readme));
  return Unquoted(readme, block, TablesIn(readme, block));
}

StatusOr<std::vector<UnquotedNumber>> UnquotedNumbersAgainst(const std::string& text,
                                                             const std::string& readme) {
  CLRVIS_ASSIGN_OR_RETURN(const auto block, TablesBlockSpan(readme));
  if (TablesBlockSpan(text).ok()) {
    return InvalidArgument("it has generated tables of its own: check it with --readme");
  }
  return Unquoted(text, {std::string::npos, std::string::npos}, TablesIn(readme, block));
}

}  // namespace clrvis::cli
