// SPDX-License-Identifier: MIT
// Context parsing: verb lexicon, stop words and greedy longest-phrase grouping.
#include "executor/specify/context_parser.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>

namespace rkg::executor::specify {

namespace {

struct Verb {
  std::string_view word, action;
};
constexpr std::array kVerbs{
    Verb{"grasp", "Grasp"}, Verb{"grab", "Grasp"}, Verb{"pick", "Grasp"}, Verb{"take", "Grasp"},
    Verb{"get", "Grasp"},   Verb{"hold", "Grasp"}, Verb{"grip", "Grasp"}, Verb{"move", "Move"},
    Verb{"put", "Move"},    Verb{"place", "Move"}, Verb{"bring", "Move"}, Verb{"transfer", "Move"},
    Verb{"carry", "Move"},  Verb{"drop", "Move"},
};
constexpr std::array<std::string_view, 16> kStopWords{
    "the", "a",    "an", "to",  "into",   "in",   "on",     "onto",
    "up",  "from", "of", "and", "please", "then", "inside", "it"};

std::vector<std::string> words(std::string_view text) {
  std::string cleaned;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    cleaned.push_back(std::isalnum(u) || c == '-' ? static_cast<char>(std::tolower(u)) : ' ');
  }
  std::istringstream in(cleaned);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

std::string lowerCase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

ParsedContext parseContext(std::string_view context, const std::vector<std::string>& phrases,
                           const std::function<bool(std::string_view)>& isNoun) {
  ParsedContext out;
  std::vector<std::vector<std::string>> phraseWords;
  for (const std::string& p : phrases) {
    auto w = words(p);
    if (!w.empty()) phraseWords.push_back(std::move(w));
  }
  // Longest phrases first, so "marker pen" wins over "pen".
  std::stable_sort(phraseWords.begin(), phraseWords.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });

  const std::vector<std::string> w = words(context);
  auto isStop = [](const std::string& word) {
    return std::find(kStopWords.begin(), kStopWords.end(), word) != kStopWords.end();
  };
  auto isPhrase = [&](std::size_t from, std::size_t to) {
    return std::any_of(phraseWords.begin(), phraseWords.end(), [&](const auto& p) {
      return p.size() == to - from &&
             std::equal(p.begin(), p.end(), w.begin() + static_cast<std::ptrdiff_t>(from));
    });
  };
  std::size_t i = 0;
  while (i < w.size()) {
    if (out.action.empty()) {
      const auto verb =
          std::find_if(kVerbs.begin(), kVerbs.end(), [&](const Verb& v) { return v.word == w[i]; });
      if (verb != kVerbs.end()) {
        out.action = std::string(verb->action);
        ++i;
        continue;
      }
    }
    if (isStop(w[i])) {
      ++i;
      continue;
    }
    if (isNoun) {
      // The noun phrase up to the next stop word (or verb), and its longest noun suffix.
      std::size_t end = i;
      while (end < w.size() && !isStop(w[end]) &&
             (end == i || std::none_of(kVerbs.begin(), kVerbs.end(),
                                       [&](const Verb& v) { return v.word == w[end]; })))
        ++end;
      bool found = false;
      for (std::size_t from = i; from < end && !found; ++from) {
        std::string phrase;
        for (std::size_t k = from; k < end; ++k) phrase += (phrase.empty() ? "" : " ") + w[k];
        if (isPhrase(from, end) || isNoun(phrase)) {
          out.mentions.push_back(std::move(phrase));
          found = true;
        }
      }
      if (found) {
        i = end;
        continue;
      }
    }
    std::size_t taken = 0;
    for (const auto& p : phraseWords) {
      if (p.size() > 1 && i + p.size() <= w.size() &&
          std::equal(p.begin(), p.end(), w.begin() + static_cast<std::ptrdiff_t>(i))) {
        taken = p.size();
        break;
      }
    }
    if (taken == 0) taken = 1;
    std::string mention;
    for (std::size_t k = i; k < i + taken; ++k) mention += (mention.empty() ? "" : " ") + w[k];
    out.mentions.push_back(std::move(mention));
    i += taken;
  }
  return out;
}

}  // namespace rkg::executor::specify
