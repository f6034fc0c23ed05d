// Not compiled: the layering check must refuse this file (review may not use Beast).
#include <boost/beast/http.hpp>
