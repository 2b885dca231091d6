#pragma once
// ContactState in an HDF5 group (io/hdf5.hpp layer), for checkpoints and bed files:
//   <group>            attribute step; with a closed top also lid_contact_starts (int64),
//                      lid_impulse [N s], lid_peak_force [N] (ContactState::Lid)
//   pairs/id_a, id_b   M        int64 (id_a < id_b)
//   pairs/shear        M x 3    m     (tangential spring of id_a against id_b)
//   pairs/roll         M x 3    N m   (EPSD2 rolling torque)
//   walls/id           W        int64
//   walls/wall, cap    W        int32 (wall 0: x = 0, 1: x = Lx, 2: y = 0, 3: y = Ly, 4: z = 0, 5: the lid z = Lz; cap 0/1)
//   walls/shear, roll  W x 3
//   ids                N        int64 (ascending)
//   force, torque      N x 3    N, N m (of the last force evaluation)
#include "dem/engine.hpp"
#include "io/hdf5.hpp"

namespace fluidbed::dem {

void write_contact_state(h5::Group& group, const ContactState& state);
//! Throws InputError naming the group when a dataset is missing or mis-shaped.
ContactState read_contact_state(const h5::Group& group);

}  // namespace fluidbed::dem
