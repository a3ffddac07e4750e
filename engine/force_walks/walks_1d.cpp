// The force walks of every built pair-term combination and kernel, in 1D.
#include "engine/force_walks_impl.hpp"

namespace engine {
template ForceWalkRunner<1>
find_force_walk<1>(const std::vector<const physics::PairTermDeclaration*>&,
                   const physics::AnyKernel&);
} // namespace engine
