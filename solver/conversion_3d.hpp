#pragma once
// Element-to-particle conversion in 3D (issue 15; conversion.hpp in 2D): a failed hexahedron
// leaves the mesh as one DES sphere of its mass at its centroid, moving at the mean of its eight
// node velocities (each node loses its eighth of the element: momentum exact, the shares' extra
// kinetic energy booked as eroded), carrying its internal energy and temperature. Its radius is
// half the cube root of its volume, the sphere that fits the cell it came from. The contact
// surfaces are rebuilt over the faces this exposes.
#include "conversion.hpp"
#include "penalty_contact_3d.hpp"
#include "state_3d.hpp"

namespace hvi {

void convert_failed_hexes(State3& s, FailedElements& failed, PenaltyContact3& contact);

}  // namespace hvi
