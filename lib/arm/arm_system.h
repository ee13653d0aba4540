#pragma once
// The arm as a Simbody system: the upper arm is Ground (shoulder and upper arm
// fixed in space, paper appendix D.2), the forearm+hand one rigid body on a
// Pin at the elbow (flexion q = 0 at full extension, positive = flexion),
// soft joint limits (MobilityLinearStop), optional passive damping, gravity,
// one MuscleForce per muscle on a ViaPointPath, and scheduled external
// loads. Each ArmSystem owns its MultibodySystem; simulations on separate
// ArmSystems may run on separate threads.

#include <Simbody.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arm/arm_dynamics.h"
#include "arm/arm_model.h"
#include "arm/arm_setup.h"
#include "common/piecewise_linear.h"
#include "control/controller.h"
#include "sim/muscle_force.h"
#include "sim/run_simulation.h"
#include "sim/schedule_clock.h"

namespace ehtm {

class ArmSystem {
 public:
  /// InputError if the setup does not fit the model.
  ArmSystem(const ArmModel& model, const ArmSetup& setup);
  ArmSystem(const ArmSystem&) = delete;
  ArmSystem& operator=(const ArmSystem&) = delete;

  /// At rest at `angle_rad`, each activation state as given (or at rest),
  /// every fibre in force equilibrium; locked if the setup holds the elbow.
  SimTK::State initialState(double angle_rad,
                            const std::vector<double>& activation_states = {}) const;

  /// Runs from `initial` to `end_time_s`; unlocks the elbow at hold_until_s.
  /// With delayed feedback the step is limited to kMaxStepPerDelay times the
  /// shortest delay. `output_stage`: what the output states are realized to
  /// (Velocity suffices for a callback that reads only angle and speed).
  SimulationStats run(const SimTK::State& initial, const IntegratorSettings& integrator,
                      double end_time_s, double dt_out_s, const OutputCallback& out,
                      SimTK::Stage output_stage = SimTK::Stage::Dynamics) const;

  /// The same run with outputs of the elbow's angle [rad] and speed [rad/s]
  /// only, read from the state vector (RunHooks::state_output): no output
  /// state is realized. Bit for bit the angles and speeds of run().
  SimulationStats runAngles(
      const SimTK::State& initial, const IntegratorSettings& integrator,
      double end_time_s, double dt_out_s,
      const std::function<void(double t, double angle_rad, double speed_rad_s)>& out)
      const;

  double angle(const SimTK::State& s) const { return forearm_.getOneQ(s, 0); }
  double angularSpeed(const SimTK::State& s) const { return forearm_.getOneU(s, 0); }
  int muscleCount() const { return static_cast<int>(muscles_.size()); }
  const MuscleForce& muscle(int i) const { return *muscles_[i]; }
  /// The elbow torque per newton of tension in muscle i (its moment arm, +
  /// flexion) from the forces its path applies. Needs Stage::Position.
  double momentArm(const SimTK::State& s, int i) const;
  /// The elbow torque of all muscles [N m]; needs Stage::Dynamics.
  double muscleTorque(const SimTK::State& s) const;
  /// The torque the joint lock exerts on the forearm [N m] (+ flexion): the
  /// joint reaction of an isometric test. 0 without a lock.
  double lockTorque(const SimTK::State& s) const;

  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  const SimTK::MobilizedBody::Pin& forearm() const { return forearm_; }
  const ArmModel& model() const { return model_; }
  /// The arm's direct right-hand side, on this system's state vector.
  const ArmDynamics& dynamics() const { return *dynamics_; }
  /// What the direct right-hand side holds fixed over a step, from a state.
  ArmStepContext stepContext(const SimTK::State& s) const;
  /// The same into `c`, reusing its storage (once per step of a run).
  void updateStepContext(const SimTK::State& s, ArmStepContext& c) const;
  /// The setup with only open-loop (alpha) controllers at these schedules.
  static ArmSetup openLoop(const std::vector<PiecewiseLinear>& stimulation);

 private:
  /// The hooks of every run: the elbow unlocked at hold_until_s, the
  /// controllers' histories copied into interpolated output states; and
  /// what the arm can give an integrator, whichever runs (each takes what it
  /// uses): the Jacobian's structure (groups for the Rosenbrock-W method's
  /// matrix) and a direct right-hand side (for dormand_prince).
  RunHooks runHooks() const;
  void addJacobianHooks(RunHooks& hooks) const;
  void addDirectHooks(RunHooks& hooks) const;
  ArmModel model_;
  ArmSetup setup_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  ScheduleClock clock_;
  SimTK::MobilizedBody::Pin forearm_;
  std::vector<const MuscleForce*> muscles_;
  const SimTK::Force::Custom::Implementation* restraints_{nullptr};  // owned by forces_
  /// The same equations without Simbody's stages, for dormand_prince.
  std::unique_ptr<const ArmDynamics> dynamics_;
};

}  // namespace ehtm
