// A shared library that is not a salamander plugin: it exports a function, but not
// salamander_plugin_entry (the host must say so, naming the file).
extern "C" __attribute__((visibility("default"))) int salamander_controller_entry(void) { return 1; }
