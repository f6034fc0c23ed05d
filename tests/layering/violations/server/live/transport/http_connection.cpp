// Not compiled: the layering check must refuse this file (the transport may not know the cluster).
#include "live/cluster/cluster_edge.hpp"
