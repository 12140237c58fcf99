// The default simulation is instantiated once here so that ordinary users compile fast.
#include "paintsph/simulation.hpp"

PAINTSPH_NAMESPACE_BEGIN

template class basic_simulation<>;

PAINTSPH_NAMESPACE_END
