#include <type_traits>

#include "wire/wire.h"

namespace graft::wire {

nlohmann::json to_json(const DetailValue& value) {
  return std::visit(
      [](const auto& held) -> nlohmann::json {
        using Held = std::decay_t<decltype(held)>;
        if constexpr (std::is_same_v<Held, JsonText>) {
          // Text that does not parse (callers pass JSON they have read) stays text.
          nlohmann::json parsed = nlohmann::json::parse(held.text, nullptr, false);
          return parsed.is_discarded() ? nlohmann::json(held.text) : parsed;
        } else if constexpr (std::is_same_v<Held, DetailValue::Nested>) {
          return to_json(*held);
        } else {
          return held;
        }
      },
      value.storage());
}

nlohmann::json to_json(const Details& details) {
  nlohmann::json object = nlohmann::json::object();
  for (const auto& entry : details.entries()) object[entry.name] = to_json(entry.value);
  return object;
}

}  // namespace graft::wire
