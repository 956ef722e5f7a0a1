// Stages 2-5 of knee_stages.hpp in order: every force element of the knee.
#include <chrono>

#include "engine/sim/knee_stages.hpp"

namespace tkasim {

void calcKneeLoads(const KneeModel& model, const KneeCalibration& calibration,
                   const MuscleDrive& drive, KneeData& data, bool time_contact) {
  if (time_contact) {
    const auto start = std::chrono::steady_clock::now();
    calcContactForces(model, data);
    data.contact_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } else {
    calcContactForces(model, data);
  }
  calcLoadsAfterContact(model, calibration, drive, data);
}

void calcLoadsAfterContact(const KneeModel& model, const KneeCalibration& calibration,
                           const MuscleDrive& drive, KneeData& data) {
  calcLigamentForces(model, calibration, data);
  calcMuscleForces(model, drive, data);
  calcExternalLoads(model, calibration, data);
}

}  // namespace tkasim
