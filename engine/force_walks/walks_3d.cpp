// The force walks of every built pair-term combination and kernel, in 3D.
#include "engine/force_walks_impl.hpp"

namespace engine {
template ForceWalkRunner<3>
find_force_walk<3>(const std::vector<const physics::PairTermDeclaration*>&,
                   const physics::AnyKernel&);
} // namespace engine
