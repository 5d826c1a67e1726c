#include "query/lexer.h"

#include <cctype>
#include <cstring>
#include <optional>

namespace bodyspace::query {
namespace {

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || static_cast<unsigned char>(c) >= 0x80; }
bool ident_char(char c) { return ident_start(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '$'; }

class Lexer {
 public:
  Lexer(const Source& s, std::size_t begin, std::size_t end) : src_(s), t_(s.text()), i_(begin), end_(end) {}

  std::size_t offset() const { return i_; }
  void seek(std::size_t offset) { i_ = offset; }

  /// Skips blanks and comments. \throw at an unterminated /* comment.
  void skip_space() {
    while (i_ < end_) {
      const char c = t_[i_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i_;
      } else if (c == '-' && peek(1) == '-') {
        while (i_ < end_ && t_[i_] != '\n') ++i_;
      } else if (c == '/' && peek(1) == '*') {
        const std::size_t at = i_;
        const std::size_t close = t_.find("*/", i_ + 2);
        if (close == std::string::npos || close + 2 > end_) throw_at(src_, at, "unterminated /* comment");
        i_ = close + 2;
      } else {
        return;
      }
    }
  }

  std::optional<Token> next() {
    skip_space();
    if (i_ >= end_) return std::nullopt;
    const std::size_t b = i_;
    const char c = t_[i_];
    Token tok{TokenKind::symbol, b, b, {}, false};
    if ((c == 'x' || c == 'X') && peek(1) == '\'') {
      ++i_;
      tok.value = quoted('\'', "blob");
      tok.kind = TokenKind::blob;
    } else if (ident_start(c)) {
      while (i_ < end_ && ident_char(t_[i_])) ++i_;
      tok.kind = TokenKind::identifier;
      tok.value = t_.substr(b, i_ - b);
    } else if (c == '"' || c == '`' || c == '[') {
      tok.kind = TokenKind::identifier;
      tok.quoted = true;
      tok.value = c == '[' ? bracketed() : quoted(c, "quoted identifier");
    } else if (c == '\'') {
      tok.kind = TokenKind::string;
      tok.value = quoted('\'', "string");
    } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && std::isdigit(static_cast<unsigned char>(peek(1))))) {
      number();
      tok.kind = TokenKind::number;
      tok.value = t_.substr(b, i_ - b);
    } else if (c == '?' || ((c == ':' || c == '@' || c == '$') && ident_start(peek(1)))) {
      ++i_;
      while (i_ < end_ && (ident_char(t_[i_]) || std::isdigit(static_cast<unsigned char>(t_[i_])))) ++i_;
      tok.kind = TokenKind::parameter;
      tok.value = t_.substr(b, i_ - b);
    } else if (c == ';') {
      ++i_;
      tok.kind = TokenKind::semicolon;
      tok.value = ";";
    } else if (c == '=' && peek(1) == '>') {
      i_ += 2;
      tok.kind = TokenKind::arrow;
      tok.value = "=>";
    } else {
      static const char* const multi[] = {"->>", "||", "<=", ">=", "==", "!=", "<>", "<<", ">>", "->"};
      for (const char* m : multi)
        if (t_.compare(i_, std::strlen(m), m) == 0 && i_ + std::strlen(m) <= end_) {
          i_ += std::strlen(m);
          break;
        }
      if (i_ == b) {
        if (!std::strchr("(),.+-*/%&|~<>=!", c)) throw_at(src_, b, std::string("unexpected character '") + c + "'");
        ++i_;
      }
      tok.value = t_.substr(b, i_ - b);
    }
    tok.end = i_;
    return tok;
  }

 private:
  char peek(std::size_t k) const { return i_ + k < end_ ? t_[i_ + k] : '\0'; }

  std::string quoted(char q, const char* what) {
    const std::size_t at = i_;
    ++i_;
    std::string out;
    while (true) {
      if (i_ >= end_) throw_at(src_, at, std::string("unterminated ") + what);
      if (t_[i_] == q) {
        if (peek(1) == q) {
          out += q;
          i_ += 2;
          continue;
        }
        ++i_;
        return out;
      }
      out += t_[i_++];
    }
  }

  std::string bracketed() {
    const std::size_t at = i_;
    const std::size_t close = t_.find(']', i_);
    if (close == std::string::npos || close >= end_) throw_at(src_, at, "unterminated [identifier]");
    std::string out = t_.substr(i_ + 1, close - i_ - 1);
    i_ = close + 1;
    return out;
  }

  void number() {
    if (t_[i_] == '0' && (peek(1) == 'x' || peek(1) == 'X')) {
      i_ += 2;
      while (i_ < end_ && std::isxdigit(static_cast<unsigned char>(t_[i_]))) ++i_;
      return;
    }
    while (i_ < end_ && std::isdigit(static_cast<unsigned char>(t_[i_]))) ++i_;
    if (i_ < end_ && t_[i_] == '.') {
      ++i_;
      while (i_ < end_ && std::isdigit(static_cast<unsigned char>(t_[i_]))) ++i_;
    }
    if (i_ < end_ && (t_[i_] == 'e' || t_[i_] == 'E')) {
      const std::size_t save = i_++;
      if (i_ < end_ && (t_[i_] == '+' || t_[i_] == '-')) ++i_;
      if (i_ < end_ && std::isdigit(static_cast<unsigned char>(t_[i_]))) {
        while (i_ < end_ && std::isdigit(static_cast<unsigned char>(t_[i_]))) ++i_;
      } else {
        i_ = save;
      }
    }
    if (i_ < end_ && ident_start(t_[i_])) throw_at(src_, i_, "malformed number");
  }

  const Source& src_;
  const std::string& t_;
  std::size_t i_, end_;
};

}  // namespace

bool Token::is_keyword(const char* keyword) const {
  if (kind != TokenKind::identifier || quoted || value.size() != std::strlen(keyword)) return false;
  for (std::size_t i = 0; i < value.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(value[i])) != std::toupper(static_cast<unsigned char>(keyword[i]))) return false;
  return true;
}

std::vector<Token> tokenize(const Source& source, std::size_t begin, std::size_t end) {
  Lexer lx(source, begin, end);
  std::vector<Token> out;
  while (auto t = lx.next()) out.push_back(std::move(*t));
  return out;
}

std::vector<ScriptPiece> split_script(const Source& source) {
  const std::string& t = source.text();
  Lexer lx(source, 0, t.size());
  std::vector<ScriptPiece> out;
  while (true) {
    lx.skip_space();
    const std::size_t start = lx.offset();
    if (start >= t.size()) break;
    // A dot command: the rest of its line, taken as it is (it need not lex as SQL). No SQL
    // statement starts with '.', so a '.' and a letter at a statement's start is one.
    if (t[start] == '.' && start + 1 < t.size() && std::isalpha(static_cast<unsigned char>(t[start + 1]))) {
      std::size_t stop = t.find('\n', start);
      if (stop == std::string::npos) stop = t.size();
      out.push_back({ScriptPiece::dot_command, start, stop});
      lx.seek(stop);
      continue;
    }
    std::size_t stop = t.size();
    std::size_t resume = t.size();
    while (auto tok = lx.next()) {
      if (tok->kind == TokenKind::semicolon) {
        stop = tok->begin;
        resume = tok->end;
        break;
      }
    }
    if (!tokenize(source, start, stop).empty()) out.push_back({ScriptPiece::statement, start, stop});
    lx.seek(resume);
  }
  return out;
}

}  // namespace bodyspace::query
