#include "nova/data/result_sink.hpp"

namespace nova {

void ResultSink::write(const SequenceResult& result) {
  begin_sequence(result.name);
  for (const auto& frame : result.frames) add_frame(frame);
  end_sequence();
}

}  // namespace nova
