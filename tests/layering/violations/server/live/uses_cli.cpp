// Not compiled: the layering check must refuse this file (the live server may not use the CLI).
#include "cli/run_output.hpp"
