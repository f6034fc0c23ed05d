#pragma once
// The golden test vectors of proto/vectors/, generated: the `proto_vectors` tool writes them,
// the C++ tests check the committed files against this, the node tests check proto.js.
#include <map>
#include <string>

namespace testing_support {

// File name -> contents (messages.json, frame_N.bin, frame_N.json).
std::map<std::string, std::string> proto_vectors();

}  // namespace testing_support
