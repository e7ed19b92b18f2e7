// The table of every scenario key: path, type, unit, valid range, meaning, and
// how it reads and writes Params. One table serves the loader (strict checking
// with the key path in every message), `magchain keys`, and the tests.
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/params.hpp"

namespace magchain {

enum class ParamKind { Bool, Int, Real, String, Vec3List };
const char* kind_name(ParamKind kind);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, Vec3s>;

struct ParamSpec {
  std::string key;  // dotted path, e.g. "fluid.viscosity"
  ParamKind kind;
  std::string unit;
  std::string doc;
  double min = 0, max = 0;           // numeric range (Int, Real)
  bool min_open = false;             // true: min itself is refused
  std::vector<std::string> choices;  // String: allowed values (empty = any)
  std::function<void(Params&, const ParamValue&)> set;
  std::function<ParamValue(const Params&)> get;
};

const std::vector<ParamSpec>& param_schema();
const ParamSpec* find_param(std::string_view key);

// Groups of keys of which at most one may be given (and, for `required`, one must).
struct ExclusiveGroup {
  std::vector<std::string> keys;
  bool required;
};
const std::vector<ExclusiveGroup>& exclusive_groups();

// The longest value of a string key (a name, a description, a path), in bytes.
inline constexpr std::size_t kMaxStringBytes = 4096;

// Checks a value against the key's type and range (and a string's length). Returns ""
// when it is valid, otherwise the reason (without the key, which the caller prefixes).
std::string check_value(const ParamSpec& spec, const ParamValue& value);
std::string format_value(const ParamValue& value);
std::string format_range(const ParamSpec& spec);

// An error about one key of a parameter set.
struct ParamError {
  std::string key;
  std::string message;
};

// Thrown when a parameter set cannot be run; names the key at fault.
class ParamException : public std::runtime_error {
 public:
  ParamException(std::string key, const std::string& message)
      : std::runtime_error(key + ": " + message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// Checks that the parameters are consistent with each other and runnable by
// this build (individual ranges are checked by check_value at load time).
std::vector<ParamError> validate(const Params& params);

// The checks of one model's own keys, called by validate() through the model's row of
// engine/model_traits (its fluid and beads, then its lubrication cut-offs).
void validate_stokes_keys(const Params& p, std::vector<ParamError>& errors);
void validate_sph_keys(const Params& p, std::vector<ParamError>& errors);
void validate_stokes_lubrication(const Params& p, std::vector<ParamError>& errors);
void validate_sph_lubrication(const Params& p, std::vector<ParamError>& errors);
void validate_rpy_keys(const Params& p, std::vector<ParamError>& errors);
void validate_rpy_lubrication(const Params& p, std::vector<ParamError>& errors);

// The default of lubrication.sph_cutoff (0 = this default), the normal part's cut-off of
// the SPH model's lubrication correction: 0.625 dx, capped at a. It depends on the
// resolution because the gap the fluid particles resolve does (about 0.6 dx, a layer of
// particles): fitted to the squeeze-force calibration with the default beads
// (bench/squeeze_force, docs/validation.md), where the worst
// median over 16 placements is within 10 % of the exact force from a gap of 1 a to 0.01 a
// for cut-offs of 0.275-0.375 a at dx = a/2, 0.175 a and 0.2083 a at a/3 (the two run) and
// 0.125-0.175 a at a/4 (the rule gives 0.3125 a, 0.2083 a and 0.1563 a). Lattice beads with the
// linear rule (the defaults before) needed 0.45-0.5 a at a/2 (max(1.8 dx^2/a, 0.625 dx) was their
// rule); set the key for them.
double default_sph_cutoff(double dx, double radius);
// lubrication.sph_cutoff as it acts: the key's value, or default_sph_cutoff when it is 0.
double effective_sph_cutoff(const Params& params);

}  // namespace magchain
