// The one translation unit that compiles Boost.Beast, Boost.Asio and Boost.URL (separate
// compilation): every other server file includes only their declarations, which keeps a 2-core
// build tolerable.
#include <boost/asio/impl/src.hpp>
#include <boost/asio/ssl/impl/src.hpp>
#include <boost/beast/src.hpp>
#include <boost/url/src.hpp>
