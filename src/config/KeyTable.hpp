// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file KeyTable.hpp
/// The table of input keys: each key's section, name, kind, allowed values, documentation, and
/// how it reads and writes Params. The parser, --help, toToml/toJson and errors all read it.
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "config/Params.hpp"

namespace shearjam::keys {

enum class Kind { Integer, Real, Word };

/// An allowed numeric interval; open ends exclude the bound.
struct Range {
  double lo, hi;
  bool loOpen = false, hiOpen = false;
  bool contains(double v) const {
    return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
  }
  std::string text() const {
    auto num = [](double x) { return std::isinf(x) ? std::string("inf") : fmt::format("{:g}", x); };
    return fmt::format("{}{}, {}{}", loOpen ? '(' : '[', num(lo), num(hi), hiOpen ? ')' : ']');
  }
};

/// One input key: where it lives, what it accepts, how to read and write it in Params.
struct KeySpec {
  std::string section, name;
  Kind kind;
  Range range{0, 0};
  /// An allowed word and what it means (config/Choices.hpp).
  struct Choice {
    std::string name, help;
  };
  std::vector<std::pair<std::string, double>> words;  // Real: words standing for values
  std::vector<Choice> choices;                        // Word: allowed values; none = any string
  std::string doc;
  std::function<void(Params&, double)> setNumber;
  std::function<double(const Params&)> getNumber;
  std::function<void(Params&, const std::string&)> setWord;
  std::function<std::string(const Params&)> getWord;

  std::string full() const { return section + "." + name; }

  bool allows(const std::string& word) const {
    if (choices.empty()) return true;
    for (const auto& c : choices)
      if (c.name == word) return true;
    return false;
  }

  std::string allowed() const {
    if (kind == Kind::Word) {
      if (choices.empty()) return "a string";
      std::string s = "one of";
      for (const auto& c : choices) s += " \"" + c.name + "\"";
      return s;
    }
    std::string s =
        fmt::format("{} in {}", kind == Kind::Integer ? "an integer" : "a number", range.text());
    for (const auto& w : words) s += " or \"" + w.first + "\"";
    return s;
  }
};

/// Every key, in the order of --help and of the resolved input.
const std::vector<KeySpec>& keySpecs();

/// The key "section.name", or null.
const KeySpec* findKey(const std::string& full);

}  // namespace shearjam::keys
