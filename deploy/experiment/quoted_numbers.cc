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

// "mean ± s.e." (2 numbers), "value [low, high]" (3), "p = X" (1), or "CLRVis ends ahead on N
// of M" (2, kind "ahead:CLRVis")
struct Quote {
  size_t at = 0;
  std::string text;
  std::vector<Written> numbers;
  std::string kind;  // "" for the forms of numbers alone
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
  // "CLRVis ends ahead on 8 of 10": a count of seeds
  static const std::regex ahead("(CLRVis|DRLHP) ends ahead on ([0-9]+) of ([0-9]+)");
  std::vector<Quote> quotes;
  const auto begin = text.begin() + static_cast<std::ptrdiff_t>(from);
  const auto end = text.begin() + static_cast<std::ptrdiff_t>(to);
  for (std::sregex_iterator m(begin, end, interval), none; m != none; ++m) {
    Quote q{from + static_cast<size_t>(m->position()), m->str(), {}, ""};
    for (int k = 0; k < 3; ++k) q.numbers.push_back(Parse((*m)[1 + 2 * k], (*m)[2 + 2 * k]));
    quotes.push_back(std::move(q));
  }
  for (std::sregex_iterator m(begin, end, pm), none; m != none; ++m) {
    Quote q{from + static_cast<size_t>(m->position()), m->str(), {}, ""};
    for (int k = 0; k < 2; ++k) q.numbers.push_back(Parse("", (*m)[1 + k]));
    quotes.push_back(std::move(q));
  }
  for (std::sregex_iterator m(begin, end, p_value), none; m != none; ++m) {
    Quote q{from + static_cast<size_t>(m->position(1)), m->str(1), {Parse("", (*m)[2])}, ""};
    quotes.push_back(std::move(q));
  }
  for (std::sregex_iterator m(begin, end, ahead), none; m != none; ++m) {
    Quote q{from + static_cast<size_t>(m->position()),
            m->str(),
            {Parse("", (*m)[2]), Parse("", (*m)[3])},
            "ahead:" + (*m)[1].str()};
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

// the cells of the tables in text[from, to) that prose quotes: of every column whose heading
// has the word "p" ("paired p", "p (rises)", "signed-rank p"), the p values; of every column
// headed "seeds CLRVis ends ahead" (or DRLHP), the counts "N of M"
std::vector<Quote> CellsIn(const std::string& text, size_t from, size_t to) {
  static const std::regex p_word("(^|[ (])p($|[ )])");
  static const std::regex ahead_heading("(CLRVis|DRLHP) ends ahead");
  static const std::regex count("([0-9]+) of ([0-9]+)");
  std::vector<Quote> values;
  std::vector<std::string> column;  // "p", "ahead:WHO" or ""
  std::string previous;
  for (size_t at = from; at < to;) {
    const size_t eol = std::min(to, text.find('\n', at));
    const std::string line = text.substr(at, eol - at);
    if (line.rfind("|---", 0) == 0) {
      column.clear();
      for (const std::string& heading : Cells(previous)) {
        std::smatch who;
        column.push_back(std::regex_search(heading, p_word)               ? "p"
                         : std::regex_search(heading, who, ahead_heading) ? "ahead:" + who[1].str()
                                                                          : "");
      }
    } else if (line.rfind("|", 0) == 0 && !column.empty()) {
      const std::vector<std::string> cells = Cells(line);
      for (size_t c = 0; c < cells.size() && c < column.size(); ++c) {
        char* end = nullptr;
        std::strtod(cells[c].c_str(), &end);
        std::smatch n;
        if (column[c] == "p" && !cells[c].empty() && *end == '\0') {
          values.push_back({at, cells[c], {Parse("", cells[c])}, ""});
        } else if (column[c].rfind("ahead:", 0) == 0 && std::regex_match(cells[c], n, count)) {
          values.push_back({at, cells[c], {Parse("", n[1]), Parse("", n[2])}, column[c]});
        }
      }
    } else {
      column.clear();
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
  if (prose.kind.empty() != table.kind.empty()) return false;
  if (!prose.kind.empty()) {
    // a count of seeds ahead: the same method's, or the other's out of the same seeds (the
    // finals of two methods are never equal to the last digit)
    const double n = prose.numbers[0].value, of = prose.numbers[1].value;
    const double tn = table.numbers[0].value, t_of = table.numbers[1].value;
    return of == t_of && (prose.kind == table.kind ? n == tn : n == t_of - tn);
  }
  if (prose.numbers.size() != table.numbers.size()) return false;
  for (size_t k = 0; k < prose.numbers.size(); ++k) {
    if (!Rounds(prose.numbers[k], table.numbers[k])) return false;
  }
  return true;
}

// the quotes of the tables in text[span)
std::vector<Quote> TablesIn(const std::string& text, std::pair<size_t, size_t> span) {
  std::vector<Quote> tables = QuotesIn(text, span.first, span.second);
  for (Quote& p : CellsIn(text, span.first, span.second)) tables.push_back(std::move(p));
  return tables;
}

// the 1-based line of text[at]
size_t LineOf(const std::string& text, size_t at) {
  return 1 + static_cast<size_t>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

// the quotes of `readme`'s prose (outside `block`, which may be {npos, npos}, and outside the
// unchecked regions) that none of `tables` rounds to
StatusOr<std::vector<UnquotedNumber>> Unquoted(const std::string& readme,
                                               std::pair<size_t, size_t> block,
                                               const std::vector<Quote>& tables) {
  // the prose: outside the block and the unchecked regions
  std::vector<std::pair<size_t, size_t>> prose;
  size_t from = 0;
  auto error = [&readme](size_t at, const std::string& what) {
    return InvalidArgument("line " + std::to_string(LineOf(readme, at)) + ": " + what);
  };
  for (size_t at = readme.find(kUncheckedBegin); at != std::string::npos;
       at = readme.find(kUncheckedBegin, from)) {
    const size_t reason_end = readme.find("-->", at);
    const size_t end = readme.find(kUncheckedEnd, at);
    const size_t next = readme.find(kUncheckedBegin, at + 1);
    if (reason_end == std::string::npos || end == std::string::npos ||
        (next != std::string::npos && next < end)) {
      return error(at, "an unchecked region without its '" + std::string(kUncheckedEnd) +
                           "' (or one inside another)");
    }
    const size_t reason_at = at + std::string(kUncheckedBegin).size();
    if (readme.substr(reason_at, reason_end - reason_at).find_first_not_of(" \n") ==
        std::string::npos) {
      return error(at, "an unchecked region must say where its numbers come from");
    }
    if (at < block.second && end > block.first) {
      return error(at, "an unchecked region across the generated tables");
    }
    prose.emplace_back(from, at);
    from = end + std::string(kUncheckedEnd).size();
  }
  if (const size_t end = readme.find(kUncheckedEnd, from); end != std::string::npos) {
    return error(end, "a '" + std::string(kUncheckedEnd) + "' without its beginning");
  }
  prose.emplace_back(from, readme.size());
  std::vector<Quote> written;
  for (const auto& [a, b] : prose) {
    // the generated block is not prose (no unchecked region crosses it: one holds it whole)
    const bool holds_block = a < block.first && b > block.second;
    for (auto& q : QuotesIn(readme, a, holds_block ? block.first : b))
      written.push_back(std::move(q));
    if (holds_block) {
      for (auto& q : QuotesIn(readme, block.second, b)) written.push_back(std::move(q));
    }
  }
  std::sort(written.begin(), written.end(),
            [](const Quote& x, const Quote& y) { return x.at < y.at; });
  std::vector<UnquotedNumber> unquoted;
  for (const Quote& q : written) {
    if (std::none_of(tables.begin(), tables.end(), [&q](const Quote& t) { return Quotes(q, t); })) {
      unquoted.push_back({LineOf(readme, q.at), q.text});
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
