#include "query/parser.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace bodyspace::query {

std::size_t SqlText::source_offset(std::size_t sql_offset) const {
  if (segments_.empty()) return 0;
  auto it = std::upper_bound(segments_.begin(), segments_.end(), sql_offset, [](std::size_t o, const Segment& s) { return o < s.sql; });
  if (it != segments_.begin()) --it;
  const std::size_t inside = sql_offset - std::min(sql_offset, it->sql);
  return it->copied ? it->source + std::min(inside, it->length) : it->source;
}

void SqlText::append(const std::string& text, std::size_t source, bool copied) {
  if (text.empty()) return;
  segments_.push_back({sql_.size(), source, text.size(), copied});
  sql_ += text;
}

void SqlText::append(const SqlText& other) {
  const std::size_t shift = sql_.size();
  for (Segment s : other.segments_) {
    s.sql += shift;
    segments_.push_back(s);
  }
  sql_ += other.sql_;
}

namespace {

// Index of the matching ')' for every '(' (and -1 elsewhere). \throw at an unmatched one.
std::vector<long> match_parentheses(const Source& src, const std::vector<Token>& t, std::size_t first, std::size_t last) {
  std::vector<long> match(t.size(), -1);
  std::vector<std::size_t> open;
  for (std::size_t i = first; i < last; ++i) {
    if (t[i].is_symbol("(")) open.push_back(i);
    else if (t[i].is_symbol(")")) {
      if (open.empty()) throw_at(src, t[i].begin, "unexpected ')'");
      match[open.back()] = static_cast<long>(i);
      open.pop_back();
    }
  }
  if (!open.empty()) throw_at(src, t[open.back()].begin, "this '(' is never closed");
  return match;
}

class Rewriter {
 public:
  Rewriter(const Source& s, const std::vector<Token>& t, std::size_t first, std::size_t last)
      : src_(s), t_(t), match_(match_parentheses(s, t, first, last)) {}

  void range(std::size_t lo, std::size_t hi, SqlText& out) {
    for (std::size_t i = lo; i < hi;) {
      const Token& tok = t_[i];
      if (tok.kind == TokenKind::arrow) throw_at(src_, tok.begin, "'=>' names an argument, so it belongs inside a function's parentheses");
      if (tok.is_symbol("(")) {
        const auto close = static_cast<std::size_t>(match_[i]);
        const bool call = i > lo && t_[i - 1].kind == TokenKind::identifier;
        copy(i, out);
        if (call) arguments(i + 1, close, out);
        else range(i + 1, close, out);
        copy(close, out);
        i = close + 1;
        continue;
      }
      copy(i, out);
      ++i;
    }
  }

 private:
  // The token with the text before it since the previous token (spaces, comments).
  void copy(std::size_t i, SqlText& out) {
    const std::size_t from = i > 0 && t_[i - 1].end <= t_[i].begin ? t_[i - 1].end : t_[i].begin;
    out.append(src_.text().substr(from, t_[i].end - from), from, true);
  }

  void arguments(std::size_t lo, std::size_t hi, SqlText& out) {
    // Split at the commas of this level.
    std::vector<std::pair<std::size_t, std::size_t>> args;
    std::size_t start = lo;
    for (std::size_t i = lo; i < hi; ++i) {
      if (t_[i].is_symbol("(")) i = static_cast<std::size_t>(match_[i]);
      else if (t_[i].is_symbol(",")) args.emplace_back(start, i), start = i + 1;
    }
    if (hi > lo) args.emplace_back(start, hi);
    bool named = false;
    for (std::size_t a = 0; a < args.size(); ++a) {
      const auto [b, e] = args[a];
      const bool is_named = e - b >= 2 && t_[b].kind == TokenKind::identifier && t_[b + 1].kind == TokenKind::arrow;
      if (is_named && e - b == 2) throw_at(src_, t_[b + 1].end, "a value is missing after '=>'");
      if (!is_named && named) throw_at(src_, b < e ? t_[b].begin : t_[b - 1].begin, "a positional argument cannot follow named ones");
      if (is_named) {
        if (!named) {
          // _named_args('a', (x), 'b', (y)): one value SQLite passes through to the function.
          out.append(a > 0 ? ", _named_args(" : "_named_args(", t_[b].begin, false);
        } else {
          out.append(", ", t_[b].begin, false);
        }
        check_unique(a, args);
        out.append(sql_string(t_[b].value) + ",", t_[b].begin, false);  // the value brings its own space
        range(b + 2, e, out);
        named = true;
      } else {
        if (a > 0) copy(b - 1, out);  // the comma
        range(b, e, out);
      }
    }
    if (named) out.append(")", t_[hi].begin, false);
  }

  void check_unique(std::size_t a, const std::vector<std::pair<std::size_t, std::size_t>>& args) {
    for (std::size_t q = 0; q < a; ++q) {
      const auto b = args[q].first;
      if (args[q].second - b >= 2 && t_[b + 1].kind == TokenKind::arrow && t_[b].value == t_[args[a].first].value)
        throw_at(src_, t_[args[a].first].begin, "the argument '" + t_[b].value + "' is named twice");
    }
  }

  const Source& src_;
  const std::vector<Token>& t_;
  std::vector<long> match_;
};

class Parser {
 public:
  Parser(const Source& s, std::size_t begin, std::size_t end)
      : src_(s), t_(tokenize(s, begin, end)), end_(end), match_(match_parentheses(s, t_, 0, t_.size())) {}

  ParsedStatement parse(std::size_t begin) {
    ParsedStatement st;
    st.begin = begin;
    st.end = end_;
    if (t_.empty()) throw_at(src_, begin, "an empty statement");
    if (at_keyword("EXPLAIN")) {
      st.explain = true;
      ++i_;
      if (at_keyword("QUERY")) {
        ++i_;
        expect_keyword("PLAN");
      }
      if (i_ >= t_.size()) throw_at(src_, end_, "EXPLAIN of what? A statement must follow");
    }
    if (at_keyword("CREATE") && (keyword_at(i_ + 1, "MODEL") || (keyword_at(i_ + 1, "OR") && keyword_at(i_ + 2, "REPLACE")))) {
      st.kind = ParsedStatement::create_model;
      create(st.create);
    } else if (at_keyword("DROP") && keyword_at(i_ + 1, "MODEL")) {
      st.kind = ParsedStatement::drop_model;
      i_ += 2;
      if (at_keyword("IF")) {
        ++i_;
        expect_keyword("EXISTS");
        st.drop.if_exists = true;
      }
      st.drop.name_at = here();
      st.drop.name = name("a model name");
      finish();
    } else if (at_keyword("EXPORT")) {
      st.kind = ParsedStatement::export_bodies;
      export_bodies(st.exported);
    } else {
      st.kind = ParsedStatement::sql;
      st.text = rewrite_sql(src_, t_, i_, t_.size());
    }
    return st;
  }

 private:
  bool keyword_at(std::size_t i, const char* k) const { return i < t_.size() && t_[i].is_keyword(k); }
  bool at_keyword(const char* k) const { return keyword_at(i_, k); }
  bool at_symbol(const char* s) const { return i_ < t_.size() && t_[i_].is_symbol(s); }
  std::size_t here() const { return i_ < t_.size() ? t_[i_].begin : end_; }
  std::string what_is_here() const { return i_ < t_.size() ? "'" + src_.text().substr(t_[i_].begin, t_[i_].end - t_[i_].begin) + "'" : "the end"; }

  void expect_keyword(const char* k) {
    if (!at_keyword(k)) throw_at(src_, here(), std::string("expected ") + k + ", found " + what_is_here());
    ++i_;
  }
  void expect_symbol(const char* s) {
    if (!at_symbol(s)) throw_at(src_, here(), std::string("expected '") + s + "', found " + what_is_here());
    ++i_;
  }
  std::string name(const char* what) {
    if (i_ >= t_.size() || (t_[i_].kind != TokenKind::identifier && t_[i_].kind != TokenKind::string))
      throw_at(src_, here(), std::string("expected ") + what + ", found " + what_is_here());
    return t_[i_++].value;
  }
  void finish() {
    if (i_ < t_.size()) throw_at(src_, here(), "unexpected " + what_is_here() + " after the end of the statement");
  }
  double number(const char* option) {
    bool negative = false;
    if (at_symbol("-")) negative = true, ++i_;
    if (i_ >= t_.size() || t_[i_].kind != TokenKind::number)
      throw_at(src_, here(), std::string("the option ") + option + " takes a number, found " + what_is_here());
    const double v = std::stod(t_[i_++].value);
    return negative ? -v : v;
  }

  void create(CreateModel& c) {
    const std::size_t create_at = here();
    ++i_;  // CREATE
    if (at_keyword("OR")) {
      ++i_;
      expect_keyword("REPLACE");
      c.or_replace = true;
    }
    expect_keyword("MODEL");
    if (at_keyword("IF")) {
      ++i_;
      expect_keyword("NOT");
      expect_keyword("EXISTS");
      c.if_not_exists = true;
    }
    if (c.or_replace && c.if_not_exists) throw_at(src_, create_at, "OR REPLACE and IF NOT EXISTS contradict each other");
    c.name_at = here();
    c.name = name("a model name");
    if (at_keyword("OPTIONS")) {
      ++i_;
      expect_symbol("(");
      while (!at_symbol(")")) {
        const std::size_t at = here();
        const std::string option = name("an option name");
        expect_symbol("=");
        if (option == "components") {
          const double k = number("components");
          // Checked before the cast: a number past int's range would be undefined behaviour
          // (found by fuzz_query).
          if (k != std::floor(k) || k < 1 || k > 100000) throw_at(src_, at, "components must be a whole number from 1 to 100000");
          c.components = static_cast<int>(k);
        } else if (option == "variance") {
          const double v = number("variance");
          if (!(v > 0 && v <= 1)) throw_at(src_, at, "variance is a share of the variance, in (0, 1]");
          c.variance = v;
        } else if (option == "features") {
          features(c);
        } else if (option == "pose") {
          const std::size_t value_at = here();
          const std::string v = name("'unposed' or 'as fitted'");
          if (v != "unposed" && v != "as fitted") throw_at(src_, value_at, "pose is 'unposed' or 'as fitted', not '" + v + "'");
          c.unposed = v == "unposed";
        } else if (option == "pca") {
          const std::size_t value_at = here();
          const std::string v = name("'gram', 'randomized' or 'automatic'");
          if (v != "gram" && v != "randomized" && v != "automatic")
            throw_at(src_, value_at, "pca is 'gram', 'randomized' or 'automatic', not '" + v + "'");
          c.pca_method = v == "gram" ? model::PcaMethod::gram : v == "randomized" ? model::PcaMethod::randomized : model::PcaMethod::automatic;
        } else if (option == "oversampling" || option == "power_iterations") {
          const double v = number(option.c_str());
          if (v != std::floor(v) || v < 0 || v > 1000) throw_at(src_, at, option + " must be a whole number from 0 to 1000");
          (option == "oversampling" ? c.oversampling : c.power_iterations) = static_cast<int>(v);
        } else if (option == "seed") {
          const double v = number("seed");
          if (v != std::floor(v) || v < 0 || v > 9007199254740992.0) throw_at(src_, at, "seed must be a whole number from 0 to 2^53");
          c.seed = static_cast<std::uint64_t>(v);
        } else {
          throw_at(src_, at,
                   "unknown option '" + option +
                       "' (CREATE MODEL takes components, variance, features, pose, pca, oversampling, power_iterations, seed)");
        }
        if (!at_symbol(",")) break;
        ++i_;
      }
      expect_symbol(")");
      if (c.components && c.variance) throw_at(src_, c.name_at, "give components or variance, not both");
    }
    expect_keyword("AS");
    if (i_ >= t_.size()) throw_at(src_, end_, "CREATE MODEL ... AS needs a SELECT");
    c.select_text = src_.text().substr(t_[i_].begin, t_.back().end - t_[i_].begin);
    c.select = rewrite_sql(src_, t_, i_, t_.size());
    i_ = t_.size();
  }

  void features(CreateModel& c) {
    if (!at_symbol("(")) throw_at(src_, here(), "features takes a list in parentheses, e.g. features = (height_m, cbrt(weight_kg))");
    const auto& match = match_;
    const auto close = static_cast<std::size_t>(match[i_]);
    std::size_t start = i_ + 1;
    for (std::size_t i = start; i <= close; ++i) {
      if (i < close && t_[i].is_symbol("(")) {
        i = static_cast<std::size_t>(match[i]);
        continue;
      }
      if (i == close || t_[i].is_symbol(",")) {
        if (i == start) {
          if (i == close && c.features.empty()) break;  // features = (): none
          throw_at(src_, i < t_.size() ? t_[i].begin : end_, "a feature is missing here");
        }
        CreateModel::Feature f;
        f.text = src_.text().substr(t_[start].begin, t_[i - 1].end - t_[start].begin);
        for (const auto& other : c.features)
          if (other.text == f.text) throw_at(src_, t_[start].begin, "the feature '" + f.text + "' is listed twice");
        f.sql = rewrite_sql(src_, t_, start, i);
        c.features.push_back(std::move(f));
        start = i + 1;
      }
    }
    i_ = close + 1;
  }

  void export_bodies(ExportBodies& e) {
    ++i_;  // EXPORT
    if (!at_symbol("(")) throw_at(src_, here(), "EXPORT takes a query in parentheses: EXPORT (SELECT ...) TO 'folder'");
    const auto close = static_cast<std::size_t>(match_[i_]);
    if (close == i_ + 1) throw_at(src_, t_[close].begin, "EXPORT () needs a query");
    e.select = rewrite_sql(src_, t_, i_ + 1, close);
    i_ = close + 1;
    expect_keyword("TO");
    e.folder_at = here();
    if (i_ >= t_.size() || t_[i_].kind != TokenKind::string) throw_at(src_, here(), "expected the folder as a string, found " + what_is_here());
    e.folder = t_[i_++].value;
    if (e.folder.empty()) throw_at(src_, e.folder_at, "the folder is empty");
    if (at_keyword("FORMAT")) {
      ++i_;
      const std::size_t at = here();
      e.format = name("a format");
      std::transform(e.format.begin(), e.format.end(), e.format.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
      if (e.format != "ply" && e.format != "obj" && e.format != "drc") throw_at(src_, at, "unknown format '" + e.format + "' (ply, obj or drc)");
    }
    if (at_keyword("OVERWRITE")) {
      ++i_;
      e.overwrite = true;
    }
    finish();
  }

  const Source& src_;
  std::vector<Token> t_;
  std::size_t end_;
  std::vector<long> match_;
  std::size_t i_ = 0;
};

}  // namespace

SqlText rewrite_sql(const Source& source, const std::vector<Token>& tokens, std::size_t first, std::size_t last) {
  SqlText out;
  Rewriter(source, tokens, first, last).range(first, last, out);
  return out;
}

ParsedStatement parse_statement(const Source& source, std::size_t begin, std::size_t end) {
  return Parser(source, begin, end).parse(begin);
}

}  // namespace bodyspace::query
