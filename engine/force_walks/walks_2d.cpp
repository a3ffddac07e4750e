// The force walks of every built pair-term combination and kernel, in 2D.
#include "engine/force_walks_impl.hpp"

namespace engine {
template ForceWalkRunner<2>
find_force_walk<2>(const std::vector<const physics::PairTermDeclaration*>&,
                   const physics::AnyKernel&);
} // namespace engine
