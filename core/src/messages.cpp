#include "swarmnav/core/messages.hpp"

namespace swarmnav::core {

const char* to_string(TaskState s) {
  switch (s) {
    case TaskState::Init:
      return "INIT";
    case TaskState::Form:
      return "FORM";
    case TaskState::Flow:
      return "FLOW";
    case TaskState::Lead:
      return "LEAD";
    case TaskState::Stop:
      return "STOP";
  }
  return "?";
}

}  // namespace swarmnav::core
