#pragma once
// Parameters of the DEM engine (docs/case-layout.md: /time/dem_step, /gravity, /domain/size,
// /contact/*, /particles/frozen) and the constants derived from them per contact kind.
// Contact model (docs/numerics.md §4.3-4.5, LIGGGHTS hooke/stiffness + tangential history + epsd2):
//   F_n = k_n delta + gamma_n v_n,  gamma_n = 2 zeta sqrt(m_eff k_n),
//   zeta = -ln e / sqrt(pi^2 + ln^2 e),  m_eff = m_i m_j/(m_i + m_j) (translational; walls: m),
//   F_t = -k_t delta_t - gamma_t v_t, |F_t| <= mu |F_n|,  gamma_t = (gamma_t/gamma_n) gamma_n,
//   EPSD2: k_r = k_t R*^2, |M_r| <= mu_r R* |F_n|;  CDT: |M_r| = mu_r k_n delta R*.
#include <cstdint>
#include <string>

#include "case/case.hpp"
#include "common/vec3.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::dem {

enum class RollingModel : std::int32_t { none = 0, epsd2 = 1, cdt = 2 };
std::string to_string(RollingModel model);
RollingModel rolling_model_of(const std::string& name);  //!< inverse of to_string; InputError if unknown

struct ContactParameters {
  double normal_stiffness = 15000.0;              //!< k_n [N/m]
  double tangential_stiffness_ratio = 2.0 / 7.0;  //!< k_t / k_n [-]
  double restitution = 0.43;                      //!< e, particle-particle [-]
  double tangential_damping_ratio = 1.0;          //!< gamma_t / gamma_n [-] (1 = LIGGGHTS)
  double friction = 0.46;                         //!< mu, particle-particle [-]
  RollingModel rolling_model = RollingModel::epsd2;
  double rolling_friction = 0.46;   //!< mu_r, particle-particle [-]
  bool rolling_arm_radius = false;  //!< R* = R for a pair instead of the reduced radius R/2
  double skin = 0.001;              //!< neighbour-list skin [m]
  double max_overlap = 0.25;        //!< overlap monitor: the largest overlap allowed, a fraction of d
  bool limit_normal_force = false;  //!< clamp F_n >= 0 (no dashpot attraction)
  double wall_restitution = 0.43;   //!< particle-wall overrides
  double wall_friction = 0.46;
  double wall_rolling_friction = 0.46;
};

struct Parameters {
  double dt = 1e-5;               //!< DEM step [s]
  Vec3 gravity{0.0, 0.0, -9.81};  //!< [m/s^2]
  Vec3 domain{0.15, 0.15, 1.05};  //!< column [0,Lx]x[0,Ly]x[0,Lz]; walls at x, y = 0, L and z = 0 [m]
  //! /domain/top "wall": a particle wall (the lid) at z = Lz with the wall contact law; the gas
  //! passes through it (the fluid solver does not see it). false ("open"): particles may leave.
  bool closed_top = true;
  ContactParameters contact;
  bool frozen = false;  //!< particles do not move (fixed bed): the engine does nothing
  int threads = 0;      //!< OpenMP threads; 0: omp_get_max_threads()
  //! Fewer threads are used when each would get fewer particles than this (at least one thread):
  //! a step of a small case is a few microseconds of work per parallel region, and on a shared,
  //! oversubscribed machine each region's barrier can cost a scheduler time slice (docs/dem.md).
  //! The count used depends only on this, `threads` and the particle count (deterministic).
  int min_particles_per_thread = 1000;

  //! The DEM keys of a validated case (the schema holds their defaults and ranges; the member
  //! initialisers above equal the schema defaults, which tests/case checks).
  static Parameters from_case(const Case& c);
};

//! Constants of one contact kind (particle-particle or particle-wall) for a given particle.
struct ContactLaw {
  double kn = 0, kt = 0;            //!< [N/m]
  double gamma_n = 0, gamma_t = 0;  //!< [N s/m]
  double mu = 0;                    //!< sliding friction [-]
  double mu_r = 0;                  //!< rolling friction [-]
  double r_eff = 0;        //!< R* [m]: R/2 (or R) particle-particle, R particle-wall (R = sphere or rod radius)
  double k_roll = 0;       //!< EPSD2 rolling stiffness k_t R*^2 [N m/rad]
  double roll_cap = 0;     //!< mu_r R* [m]: |M_r| <= roll_cap |F_n|
  double cdt_torque = 0;   //!< CDT: mu_r k_n R* [N]: |M_r| = cdt_torque delta
  double inertia_eff = 0;  //!< CDT stabiliser: I_i I_j/(I_i + I_j) (walls I_i) [kg m^2]
  double m_eff = 0;        //!< translational effective mass [kg]
};

//! zeta = -ln e / sqrt(pi^2 + ln^2 e), the damping ratio that gives restitution e (e in (0, 1]).
double damping_ratio(double restitution);

//! The two laws of a monodisperse store: [0] particle-particle, [1] particle-wall.
struct ContactLaws {
  ContactLaw pair, wall;
};
ContactLaws make_contact_laws(const ContactParameters& contact, const ParticleStore& store);

//! Duration of one normal contact, t_c = pi / sqrt(k/m - (gamma/2m)^2), for each contact kind that
//! the store's shape has; rods use the rotation-inclusive effective mass at the tip,
//! 1/m* = 1/m + a^2/I_t per rod (a = half segment length). gamma is the translational-mass
//! damping coefficient, as the engine applies it.
struct ContactTime {
  std::string
      kind;  //!< "sphere-sphere", "sphere-wall", "rod tip-tip", "rod tip-wall", "rod side-side", the packed-bed kinds, ...
  double m_eff = 0;     //!< [kg]
  double duration = 0;  //!< t_c [s] (infinite when overdamped)
  double steps = 0;     //!< t_c / dt
  //! omega dt over the explicit dashpot's stability limit 2 (sqrt(1 + zeta^2) - zeta), the larger
  //! of the normal and the tangential spring-dashpot; above 1 the contact's oscillation grows.
  double damping_number = 0;
  std::string damping_mode;  //!< "normal" or "tangential": which one gives damping_number
};
std::vector<ContactTime> contact_times(const Parameters& params, const ParticleStore& store);

//! The contact kind of `times` (not empty) with the largest damping number.
const ContactTime& most_damped(const std::vector<ContactTime>& times);

//! The packed-bed kinds of contact_times: one pair contact's tangential spring-dashpot when each
//! particle's spin is held by z sticking contacts, as in a settled or defluidised bed: z = 4 for
//! spheres (a frictional packing's mechanical coordination; the demo's beds have 3.3-3.7 contacts
//! per particle), 6 for rods (the AR-4 beds: 6.9); both measured at the edge (docs/stability.md).
inline constexpr int kPackedSphereContacts = 4;
inline constexpr int kPackedRodContacts = 6;
inline constexpr const char* kPackedSphereKind = "packed-bed sphere-sphere";
inline constexpr const char* kPackedRodKind = "packed-bed rod side-side";

//! Refuses (InputError with the numbers) a DEM step that resolves some contact in fewer than
//! `min_steps` steps, or whose damping number exceeds 1 (a dashpot too strong for the explicit
//! step). Returns the contact times for logging.
std::vector<ContactTime> check_time_step(const Parameters& params, const ParticleStore& store, double min_steps = 10.0);

}  // namespace fluidbed::dem
