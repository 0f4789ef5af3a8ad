// Malformed parameter declarations (issue 13): one source, one broken declaration per build
// define (broken_plugins.cmake builds each variant as its own plugin). The host must refuse each
// on loading, and in --describe-plugin, naming the parameter and what is wrong.
#include <cmath>
#include <cstddef>

#include "raw_table.hpp"

namespace {

#define GOOD_PARAM {"fail_at_s", SALAMANDER_PARAM_DOUBLE, "s", "0", 0.0, 1e6, "time of the first failing step"}

#if defined(BAD_PARAM_MIN_GT_MAX)
const char* const kName = "param_min_gt_max";
const salamander_param_decl kBad[] = {
    GOOD_PARAM, {"gain", SALAMANDER_PARAM_DOUBLE, "1", "0.5", 1.0, 0.0, "min above max"}};
#elif defined(BAD_PARAM_DUPLICATE)
const char* const kName = "param_duplicate";
const salamander_param_decl kBad[] = {
    GOOD_PARAM, {"gain", SALAMANDER_PARAM_DOUBLE, "1", "0.5", 0.0, 1.0, "first"},
    {"gain", SALAMANDER_PARAM_INT, "1", "1", 0.0, 3.0, "second, same name"}};
#elif defined(BAD_PARAM_BAD_TYPE)
const char* const kName = "param_bad_type";
const salamander_param_decl kBad[] = {
    GOOD_PARAM, {"gain", static_cast<salamander_param_type>(7), "1", "0.5", 0.0, 1.0, "no such type"}};
#elif defined(BAD_PARAM_BAD_NAME)
const char* const kName = "param_bad_name";
const salamander_param_decl kBad[] = {
    GOOD_PARAM, {"gain.max", SALAMANDER_PARAM_DOUBLE, "1", "0.5", 0.0, 1.0, "a dot in the name"}};
#elif defined(BAD_PARAM_EMPTY_NAME)
const char* const kName = "param_empty_name";
const salamander_param_decl kBad[] = {GOOD_PARAM, {"", SALAMANDER_PARAM_DOUBLE, "1", "0.5", 0.0, 1.0, "no name"}};
#elif defined(BAD_PARAM_NULL_NAME)
const char* const kName = "param_null_name";
const salamander_param_decl kBad[] = {GOOD_PARAM, {nullptr, SALAMANDER_PARAM_DOUBLE, "1", "0.5", 0.0, 1.0, "no name"}};
#elif defined(BAD_PARAM_NAN_RANGE)
const char* const kName = "param_nan_range";
const salamander_param_decl kBad[] = {
    GOOD_PARAM, {"phases", SALAMANDER_PARAM_LIST, "1", "[0]", NAN, 1.0, "min is NaN"}};
#elif defined(BAD_PARAM_NULL_DEFAULT)
const char* const kName = "param_null_default";
const salamander_param_decl kBad[] = {
    GOOD_PARAM, {"mode", SALAMANDER_PARAM_STRING, "", nullptr, 0.0, 0.0, "no default"}};
#elif defined(BAD_PARAM_TOO_MANY)
const char* const kName = "param_too_many";
const salamander_param_decl kBad[] = {GOOD_PARAM};  // num_params overstated below
#else
#error "define one BAD_PARAM_* variant"
#endif

salamander_plugin Make() {
  salamander_plugin t = broken_raw::ValidTable(kName);
  t.params = kBad;
  t.num_params = sizeof kBad / sizeof kBad[0];
#if defined(BAD_PARAM_TOO_MANY)
  t.num_params = size_t{1} << 60;  // the host must not read (or allocate for) that many
#endif
  return t;
}

}  // namespace

BROKEN_RAW_ENTRY(Make())
