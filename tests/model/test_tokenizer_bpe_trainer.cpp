// BPE trainer: determinism, NOVA's single tokens, exact round trips, save/load.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include <unistd.h>

#include "nova/core/error.hpp"
#include "nova/model/bpe_trainer.hpp"
#include "nova/model/tokenizer_unicode.hpp"

namespace fs = std::filesystem;
using nova::Tokenizer;

namespace {

// NOVA prompts (docs/design.md §1.2) with varied classes, frames and answers — the corpus the bundled
// model's vocabulary is trained on, built here without the prompt serializer.
std::vector<std::string> prompt_corpus(int n, unsigned seed) {
  const std::vector<std::string> classes = {"car", "cyclist", "Unknown", "pedestrian", "truck", "van", "bus"};
  std::mt19937 rng(seed);
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    const int frame = static_cast<int>(rng() % 800) + 3, hist = static_cast<int>(rng() % 4);
    std::string p = "Task: 3D Association.\nHistory:\n";
    if (hist == 0) p += "(none)\n";
    for (int h = 0; h < hist; ++h)
      p += "<box> Role:history_" + std::to_string(h) + " Class:" + classes[rng() % classes.size()] + " Frame:" +
           std::to_string(frame - hist + h) + "\n";
    p += "Candidate:\n<box> Role:candidate Class:" + classes[rng() % classes.size()] + " Frame:" + std::to_string(frame) +
         "\nQuestion: Is this the same object?\nAnswer:" + (rng() % 2 ? " Yes" : " No");
    out.push_back(std::move(p));
  }
  return out;
}

// Prompts plus free text of pseudo-random words: enough distinct pairs to fill any vocabulary.
std::vector<std::string> mixed_corpus(int n, unsigned seed) {
  auto out = prompt_corpus(n, seed);
  std::mt19937 rng(seed + 100);
  for (int i = 0; i < n; ++i) {
    std::string line = "label:";
    for (int w = 0; w < 6; ++w) {
      line += ' ';
      const int len = 2 + static_cast<int>(rng() % 7);
      for (int k = 0; k < len; ++k) line += static_cast<char>('a' + rng() % 12);
    }
    out.push_back(line);
  }
  return out;
}

}  // namespace

TEST(BpeTrainer, PromptOnlyCorpusSaturatesWithEveryWordOneToken) {
  // NOVA prompts have few distinct pre-tokens (digits are split one by one), so training stops
  // once every pre-token seen twice is a single token — more vocabulary would never be used.
  const auto corpus = prompt_corpus(2000, 1);
  const Tokenizer t = nova::train_byte_level_bpe(corpus, 2000, {"<box>"});
  EXPECT_LT(t.vocab_size(), 2000);
  for (const auto& p : corpus)
    for (const std::string& piece : t.pre_tokenize(p)) EXPECT_EQ(t.encode(piece).size(), 1u) << piece;
}

TEST(BpeTrainer, DeterministicAndSized) {
  const auto corpus = mixed_corpus(2000, 1);
  const Tokenizer a = nova::train_byte_level_bpe(corpus, 600, {"<box>"});
  const Tokenizer b = nova::train_byte_level_bpe(corpus, 600, {"<box>"});
  EXPECT_EQ(a.to_json_text(), b.to_json_text());
  EXPECT_EQ(a.vocab_size(), 600);
  EXPECT_EQ(a.token_id("<box>"), 599);  // specials come last
  EXPECT_EQ(a.num_merges(), 600u - 256u - 1u);
  // A different corpus gives a different vocabulary.
  const Tokenizer c = nova::train_byte_level_bpe(mixed_corpus(2000, 2), 600, {"<box>"});
  EXPECT_NE(a.to_json_text(), c.to_json_text());
}

TEST(BpeTrainer, DecisionTokensAndBoxAreSingleTokens) {
  const auto corpus = prompt_corpus(500, 3);
  for (int vocab : {300, 512, 2000}) {
    const Tokenizer t = nova::train_byte_level_bpe(corpus, vocab, {"<box>"});
    ASSERT_TRUE(t.token_id("<box>").has_value());
    EXPECT_EQ(t.encode(" Yes").size(), 1u) << vocab;
    EXPECT_EQ(t.encode(" No").size(), 1u) << vocab;
    EXPECT_EQ(t.encode("<box>"), std::vector<int>{*t.token_id("<box>")});
    EXPECT_EQ(t.token_id("ĠYes"), t.encode(" Yes")[0]);
    EXPECT_EQ(t.token_id("ĠNo"), t.encode(" No")[0]);
    // The answer at the end of a prompt is that same single token.
    const auto ids = t.encode(corpus[0]);
    const std::string last = corpus[0].substr(corpus[0].rfind(' '));
    EXPECT_EQ(ids.back(), t.encode(last)[0]);
  }
}

TEST(BpeTrainer, LearnsPromptWordsAndCompressesPrompts) {
  const auto corpus = prompt_corpus(2000, 4);
  const Tokenizer t = nova::train_byte_level_bpe(corpus, 1000, {"<box>"});
  // Frequent template words become one token each.
  for (const char* w : {" Role", "Task", " Association", " Frame", "Candidate", " object"}) EXPECT_EQ(t.encode(w).size(), 1u) << w;
  // Far fewer tokens than bytes.
  const auto ids = t.encode(corpus[5]);
  EXPECT_LT(ids.size() * 3, corpus[5].size());
}

TEST(BpeTrainer, EncodeDecodeIdentityOnCorpusAndRandomText) {
  const auto corpus = mixed_corpus(800, 5);
  const Tokenizer t = nova::train_byte_level_bpe(corpus, 800, {"<box>"});
  for (const auto& p : corpus) EXPECT_EQ(t.decode(t.encode(p)), p);
  std::mt19937 rng(11);
  for (int i = 0; i < 300; ++i) {
    std::string s;
    const int n = 1 + static_cast<int>(rng() % 30);
    for (int k = 0; k < n; ++k) {
      const char32_t pick[] = {U'a', U'Z', U' ', U'\n', U'\t', U'7', U'.', U'é', U'中', U'🚗', U'<', U'>', U'x', U'_'};
      nova::append_utf8(s, pick[rng() % (sizeof pick / sizeof pick[0])]);
    }
    EXPECT_EQ(t.decode(t.encode(s)), nova::nfc_normalize(s));
  }
}

TEST(BpeTrainer, SavedVocabularyLoadsBackIdentically) {
  const auto corpus = mixed_corpus(600, 6);
  const Tokenizer t = nova::train_byte_level_bpe(corpus, 700, {"<box>", "<pad>"});
  const fs::path dir = fs::temp_directory_path() / ("nova_test_bpe_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "tokenizer.json").string();
  t.save(path);
  const Tokenizer back = Tokenizer::from_file(path);
  EXPECT_EQ(back.vocab_size(), t.vocab_size());
  EXPECT_EQ(back.token_id("<pad>"), 699);
  for (const auto& p : corpus) EXPECT_EQ(back.encode(p), t.encode(p));
  fs::remove_all(dir);
}

TEST(BpeTrainer, MinFrequencyStopsEarlyAndBadSizesAreErrors) {
  const Tokenizer t = nova::train_byte_level_bpe({"ab ab ab", "cd"}, 5000, {});
  EXPECT_LT(t.vocab_size(), 300);  // only pairs seen >= 2 times are merged
  EXPECT_EQ(t.encode("ab").size(), 1u);
  EXPECT_EQ(t.encode("cd").size(), 2u);
  try {
    nova::train_byte_level_bpe({"x"}, 256, {"<box>"});
    FAIL() << "expected an error";
  } catch (const nova::Error& e) {
    EXPECT_STREQ(e.what(), "bpe trainer: vocab_size 256 is below 256 byte tokens + 1 special tokens");
  }
}
