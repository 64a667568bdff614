#pragma once
// Skipping the random initialisation of a decoder whose every parameter is about to be
// overwritten (loading a checkpoint, casting a copy): a Llama-3.2-3B shape spent ~150 s of its
// 162 s load drawing 3.2 G random numbers on one thread that the checkpoint then replaced.
// While a SkipParameterInit is alive on a thread, the decoder's layers (LoraLinear, the token
// embedding) allocate their parameters uninitialised. Without one, initialisation is unchanged
// (the same random stream as torch.nn.Linear / nn.Embedding, so seeded training is reproducible).
namespace nova::model {

inline bool& parameter_init_skipped() {
  thread_local bool skipped = false;
  return skipped;
}

class SkipParameterInit {
 public:
  SkipParameterInit() : previous_(parameter_init_skipped()) { parameter_init_skipped() = true; }
  ~SkipParameterInit() { parameter_init_skipped() = previous_; }
  SkipParameterInit(const SkipParameterInit&) = delete;
  SkipParameterInit& operator=(const SkipParameterInit&) = delete;

 private:
  bool previous_;
};

}  // namespace nova::model
