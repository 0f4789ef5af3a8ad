/* plugin_api.h -- the C ABI between salamander hosts and controller plugins.
 *
 * A plugin is a shared library (CMake MODULE) exporting exactly one symbol:
 *
 *     const salamander_plugin* salamander_plugin_entry(void);
 *
 * The table it returns is checked by the host: abi_version must be one the host loads
 * (SALAMANDER_PLUGIN_ABI_VERSION_MIN to SALAMANDER_PLUGIN_ABI_VERSION) and struct_size must
 * cover that version's table. Within one major version of libsalamander fields are only
 * appended, to the table and to the sensors.
 *
 * ABI 2 (libsalamander 0.2) over ABI 1: the sensors struct starts with its own size
 * (struct_size), so later sensors can be appended without another break, and the table gains
 * gait(): the controller declares its gait period and drive. A host hands an ABI-1 plugin the
 * ABI-1 sensors (salamander_sensors_v1) and reads its gait period, as before, from a telemetry
 * value named "frequency_Hz".
 * No C++ exception may cross this boundary: every function returns a status code and writes
 * a message into the caller's error buffer (see salamander/plugin.hpp for a helper).
 */
#ifndef SALAMANDER_PLUGIN_API_H
#define SALAMANDER_PLUGIN_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SALAMANDER_PLUGIN_ABI_VERSION 2u
#define SALAMANDER_PLUGIN_ABI_VERSION_MIN 1u
#define SALAMANDER_PLUGIN_ENTRY_SYMBOL "salamander_plugin_entry"

/* Status codes returned by plugin functions. */
#define SALAMANDER_OK 0
#define SALAMANDER_ERROR 1

typedef enum salamander_param_type {
  SALAMANDER_PARAM_DOUBLE = 0, /* a finite real number */
  SALAMANDER_PARAM_INT = 1,    /* an integer (carried in value.number) */
  SALAMANDER_PARAM_BOOL = 2,   /* true/false (carried in value.number as 0/1) */
  SALAMANDER_PARAM_STRING = 3, /* text */
  SALAMANDER_PARAM_LIST = 4    /* a list of real numbers */
} salamander_param_type;

/* One declared parameter. default_value is YAML text ("2.0", "[0, 0.5]", "walk"). */
typedef struct salamander_param_decl {
  const char* name;
  salamander_param_type type;
  const char* unit;          /* "Hz", "1", "s", ... ("" when unitless) */
  const char* default_value; /* YAML text of the default */
  double min;                /* inclusive range for numbers and list elements */
  double max;
  const char* doc;           /* one line */
} salamander_param_decl;

/* One parameter value handed to create(), after the host validated it. */
typedef struct salamander_param_value {
  const char* name;
  salamander_param_type type;
  double number;          /* DOUBLE, INT, BOOL */
  const char* text;       /* STRING */
  const double* list;     /* LIST */
  size_t list_size;
} salamander_param_value;

typedef struct salamander_create_args {
  size_t num_muscles;
  const char* const* muscle_names; /* the plugin maps its outputs by these names */
  size_t num_joints;
  const char* const* joint_names;
  double control_step_s; /* the controller is stepped once every control_step_s */
  uint64_t seed;
  size_t num_params;
  const salamander_param_value* params; /* every declared parameter, defaults filled in */
} salamander_create_args;

/* What the controller senses at each control tick (SI units). A plugin reads a field appended
 * after its own ABI's fields only if struct_size covers it. */
typedef struct salamander_sensors {
  uint32_t struct_size; /* sizeof(salamander_sensors) as the host was compiled (ABI 2) */
  double time_s;
  size_t num_joints;
  const double* joint_angle_rad;
  const double* joint_rate_rad_s;
  double com_m[3];
  double com_velocity_m_s[3];
  double heading_rad;
  double foot_force_N[4]; /* lf, rf, lh, rh */
  uint8_t foot_down[4];
} salamander_sensors;

/* The sensors of ABI 1 (no struct_size), handed to ABI-1 plugins. */
typedef struct salamander_sensors_v1 {
  double time_s;
  size_t num_joints;
  const double* joint_angle_rad;
  const double* joint_rate_rad_s;
  double com_m[3];
  double com_velocity_m_s[3];
  double heading_rad;
  double foot_force_N[4];
  uint8_t foot_down[4];
} salamander_sensors_v1;

/* The controller's gait now (ABI 2). Zero means "none": a standing controller has no period; a
 * prescribed pattern has no drive. */
typedef struct salamander_gait {
  double period_s;        /* the gait's cycle period, s (metrics cut cycles by it) */
  double drive;           /* descending drive of a CPG, in its own units */
  double drive_threshold; /* the drive above which it swims instead of walking */
} salamander_gait;

typedef struct salamander_plugin {
  uint32_t abi_version; /* SALAMANDER_PLUGIN_ABI_VERSION */
  uint32_t struct_size; /* sizeof(salamander_plugin) as the plugin was compiled */
  const char* name;     /* e.g. "prescribed" */
  const char* version;  /* the plugin's own version */
  const char* description;
  size_t num_params;
  const salamander_param_decl* params;

  int (*create)(const salamander_create_args* args, void** instance, char* err, size_t err_size);
  void (*destroy)(void* instance);
  int (*reset)(void* instance, char* err, size_t err_size);
  /* Writes num_muscles activations in [0, 1], in the order of create()'s muscle_names. */
  int (*step)(void* instance, const salamander_sensors* sensors, double* activations,
              size_t num_muscles, char* err, size_t err_size);
  /* State save/restore: size first, then the bytes. */
  int (*state_size)(void* instance, size_t* size, char* err, size_t err_size);
  int (*save_state)(void* instance, uint8_t* buffer, size_t size, char* err, size_t err_size);
  int (*restore_state)(void* instance, const uint8_t* buffer, size_t size, char* err,
                       size_t err_size);
  /* Optional (may be NULL): named internal values for telemetry. Returns how many values the
   * plugin has; writes at most capacity of them. Names stay valid until destroy(). */
  size_t (*telemetry)(void* instance, const char** names, double* values, size_t capacity);
  /* ABI 2. Optional (may be NULL: no gait declared): fills *gait for the current time. */
  int (*gait)(void* instance, salamander_gait* gait, char* err, size_t err_size);
} salamander_plugin;

/* The size of an ABI-1 table: every field up to telemetry. */
#define SALAMANDER_PLUGIN_V1_STRUCT_SIZE (offsetof(salamander_plugin, telemetry) + sizeof(void*))

typedef const salamander_plugin* (*salamander_plugin_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* SALAMANDER_PLUGIN_API_H */
