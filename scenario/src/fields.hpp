#pragma once
// Private to the scenario library: the tables of numeric parameters (one row per YAML key) shared
// by the loader, the validator, the emitter, equality and the key reference, so that a parameter
// added to a table is parsed, checked, written and documented in one place.
#include "swarmnav/scenario/scenario.hpp"

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace swarmnav::scenario::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// An interval of valid values; the bounds are inclusive or exclusive.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_incl = false;
  bool hi_incl = false;
  bool contains(double v) const;
  std::string text() const;  ///< "> 0", ">= 1", "in (0, 1)", "in [-180, 180]"
};

Range positive();      ///< (0, inf)
Range non_negative();  ///< [0, inf)
Range open01();        ///< (0, 1)
Range period();        ///< (0, 1] s

template <class T>
struct DoubleField {
  const char* key;
  double T::*member;
  Range range;
  const char* unit;    ///< "s", "m", "-" for none
  const char* source;  ///< thesis table / section
  const char* doc;
};

const std::vector<DoubleField<agent::OutdoorParams>>& outdoor_fields();
const std::vector<DoubleField<agent::ControlTuning>>& control_fields();
const std::vector<DoubleField<agent::IndoorParams>>& indoor_fields();
const std::vector<DoubleField<core::ChannelParams>>& channel_fields();
const std::vector<DoubleField<sim::QuadrotorParams>>& quadrotor_fields();

/// Key path -> 1-based line of that key in the file it was loaded from.
using LineMap = std::map<std::string, int>;

/// What the loader knows about how keys were written, so that errors name the key the user wrote.
struct Origin {
  std::string file;
  std::string base_dir;  ///< folder relative paths in the file are relative to ("" = the working directory)
  LineMap lines;
  bool agents_generated = false;  ///< agents came from agents.count/spacing, not agents.list
  /// Line of `key`, else of its closest parent present in the file; 0 when none.
  int line_of(const std::string& key) const;
};

/// Every range and cross-field check. Throws ScenarioError.
void validate_impl(const Scenario& s, const Origin& origin);

/// Shortest decimal text that reads back to exactly v ("0.1", "1e-04", "200").
std::string format_double(double v);
std::string format_vec(const double* v, int n);
/// Levenshtein distance (for "did you mean").
int edit_distance(const std::string& a, const std::string& b);
/// The closest candidate when it is close enough to be a likely typo, else "".
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace swarmnav::scenario::detail
