// The exceptions' key functions: their vtables and type info are emitted here, in the core.
#include "primgrasp/error.h"

namespace primgrasp {

ConfigError::~ConfigError() = default;
InputError::~InputError() = default;
OutputError::~OutputError() = default;
PluginError::~PluginError() = default;

}  // namespace primgrasp
