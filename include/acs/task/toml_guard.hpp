// SPDX-License-Identifier: Apache-2.0
// A guard in front of toml++ 3.3.0 (Debian 12's libtomlplusplus-dev), shared by the task's
// configuration loader and the simulator's scenario loader.
//
// toml++ 3.3.0 reaches TOML_UNREACHABLE (__builtin_unreachable: undefined behaviour) in
// impl::is_non_ascii_horizontal_whitespace() for most non-ASCII code points (U+00A1–U+0499,
// U+2F0E–U+3307, U+FB86–U+FEFE, except the whitespace ones), which the parser calls on a
// character where whitespace may stand: outside strings and comments (`rate_hz = 10°`), and
// after a line-ending backslash in a multi-line basic string (upstream marzer/tomlplusplus
// issues 190 and 295, fixed after 3.3.0). Found by tests/fuzz/fuzz_scenario_loader.
//
// TOML allows non-ASCII text only in strings and comments, so refusing every non-ASCII byte
// outside them (and right after a line-ending backslash) changes only the message of a
// document toml++ would refuse anyway. No allocation, no exceptions.
#pragma once

#include <cstdint>
#include <string_view>

namespace acs::task {

struct TomlGuardError {
  std::uint32_t line = 0;    // 1-based
  std::uint32_t column = 0;  // 1-based, in code points (as toml++ counts)
};

// True if toml++ can parse `text` without reaching its unreachable branch; otherwise false
// and the position of the first offending character.
inline bool toml_text_is_safe(std::string_view text, TomlGuardError& where) noexcept {
  enum class State : std::uint8_t { kNormal, kComment, kBasic, kLiteral, kMlBasic, kMlLiteral };
  State st = State::kNormal;
  bool after_line_backslash = false;  // in kMlBasic: after '\' and only whitespace since
  // A quote opens a string only at the start of a token. On a malformed value toml++ reads
  // the rest of the token (up to whitespace, ']', '}', ',' or '#') testing every character
  // for whitespace, quotes and all ("+x'é", "1='é"), so a quote inside a token opens
  // nothing here. '[', '{' and '=' keep the state ("= [\"é\"]" is a string, "a=\"é\"" is
  // refused: conservative).
  bool token_start = true;
  // A quote this guard took for opening nothing may open a string for toml++ (a dotted key:
  // "0.'#'" is the key 0.#), so what follows on that line may be inside or outside a string
  // for toml++ whatever it is here: the rest of such a line gets no non-ASCII leniency (no
  // quote opens a string, a '#' opens a strict comment). Found by
  // tests/fuzz/fuzz_scenario_loader ("0.'#'\xC2\xB0").
  bool unsure_quote = false;
  bool strict_comment = false;
  std::uint32_t line = 1;
  std::uint32_t column = 0;
  const std::size_t n = text.size();
  auto run_of = [&](std::size_t i, char q) {
    std::size_t k = 0;
    while (i + k < n && text[i + k] == q) ++k;
    return k;
  };
  auto refuse = [&]() {
    where = TomlGuardError{line, column > 0 ? column : 1};  // 0: a stray continuation byte
    return false;
  };
  // At a quote inside a multi-line string: a run of three or more is the closing delimiter,
  // with up to two quotes of content before it.
  auto close_multiline = [&](std::size_t& i, char q) {
    const std::size_t k = run_of(i, q);
    if (k >= 3) {
      const std::size_t take = k > 5 ? 5 : k;
      i += take - 1;
      column += static_cast<std::uint32_t>(take - 1);
      st = State::kNormal;
    }
  };
  std::size_t start = 0;
  if (n >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") {
    start = 3;  // a UTF-8 byte order mark, which toml++ skips
  }
  for (std::size_t i = start; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c & 0xC0) != 0x80) {
      ++column;  // a code point starts here (continuation bytes are not counted)
    }
    if (c == '\n') {
      // Reported positions are those of the offending character, on this or a later line.
      ++line;
      column = 0;
      if (st == State::kComment || st == State::kBasic || st == State::kLiteral) {
        st = State::kNormal;  // toml++ ends (or refuses) these at the line break
      }
      if (st == State::kNormal) {
        token_start = true;
      }
      unsure_quote = false;
      strict_comment = false;
      continue;
    }
    const bool non_ascii = c >= 0x80;
    switch (st) {
      case State::kNormal:
        if (non_ascii) {
          return refuse();
        }
        if (c == ' ' || c == '\t' || c == '\r' || c == ']' || c == '}' || c == ',') {
          token_start = true;
        } else if (c == '#') {
          st = State::kComment;
          strict_comment = unsure_quote;
        } else if ((c == '"' || c == '\'') && token_start && !unsure_quote) {
          const bool multi = run_of(i, static_cast<char>(c)) >= 3;
          st = c == '"' ? (multi ? State::kMlBasic : State::kBasic)
                        : (multi ? State::kMlLiteral : State::kLiteral);
          if (multi) {
            i += 2;
            column += 2;
          }
          token_start = false;  // what follows the closing quote continues the token
        } else {
          if (c == '"' || c == '\'') {
            unsure_quote = true;  // inside a token: opens nothing here, maybe a string there
          }
          if (c != '[' && c != '{' && c != '=') {
            token_start = false;
          }
        }
        break;
      case State::kComment:
        if (non_ascii && strict_comment) {
          return refuse();
        }
        break;
      case State::kBasic:
        if (c == '\\' && i + 1 < n && static_cast<unsigned char>(text[i + 1]) < 0x80 &&
            text[i + 1] != '\n') {
          ++i;  // an escaped character (\" does not end the string)
          ++column;
        } else if (c == '"') {
          st = State::kNormal;
        }
        break;
      case State::kLiteral:
        if (c == '\'') {
          st = State::kNormal;
        }
        break;
      case State::kMlBasic:
        if (after_line_backslash) {
          if (c == ' ' || c == '\t' || c == '\r') {
            break;
          }
          if (non_ascii) {
            return refuse();
          }
          after_line_backslash = false;
        }
        if (c == '\\') {
          const unsigned char next = i + 1 < n ? static_cast<unsigned char>(text[i + 1]) : 0;
          if (next == ' ' || next == '\t' || next == '\r' || next == '\n' || next >= 0x80) {
            after_line_backslash = true;  // toml++ checks the next character for whitespace
          } else if (next != 0) {
            ++i;  // an escaped character
            ++column;
          }
        } else if (c == '"') {
          close_multiline(i, '"');
        }
        break;
      case State::kMlLiteral:
        if (c == '\'') {
          close_multiline(i, '\'');
        }
        break;
    }
  }
  return true;
}

// Error messages are one line, but toml++ quotes the offending text in its descriptions and
// a quoted TOML key may hold any escaped character: control characters (a line break would
// split the message) become spaces. Found by tests/fuzz/fuzz_scenario_loader.
inline char printable(char c) noexcept {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 || u == 0x7f) ? ' ' : c;
}
inline void make_one_line(char* s) noexcept {
  for (; *s != '\0'; ++s) {
    *s = printable(*s);
  }
}

}  // namespace acs::task
