// Not compiled: the layering check must refuse this file (the command line reaches the live
// server through its composition root, never its shared context).
#include "live/hub.hpp"
