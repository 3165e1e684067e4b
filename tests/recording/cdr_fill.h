#pragma once
// Test helper: CDR of one message of a ros2msg schema with every field set to
// a value of its own (seeded), written from the schema alone, so no topic
// needs its own code. Enums (uint32) stay small so they are valid enumerators.

#include <string>
#include <vector>

#include "recording/ros2msg_decoder.h"
#include "recording/topic_schemas.h"

namespace ehs::recording::testing {

std::string cdr_with_every_field(const TopicSchema& schema, int seed,
                                 std::vector<FieldValue>* expected);

}  // namespace ehs::recording::testing
