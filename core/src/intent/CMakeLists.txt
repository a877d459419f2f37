# Shared control (docs/intent.md): the intent tracker, intent config and scorer loading.
primgrasp_add_stage(intent SOURCES intent.cpp DEPS yaml-cpp pg::valijson)
