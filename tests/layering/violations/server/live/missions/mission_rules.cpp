// Not compiled: the layering check must refuse this file (a mission may not know a protocol).
#include "live/foxglove/foxglove_connection.hpp"
