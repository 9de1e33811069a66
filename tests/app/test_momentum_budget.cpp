// Free flight's coupling, by the momentum budget of the whole system: in a domain periodic on
// every axis nothing acts from outside but gravity on the body, so the fluid's momentum plus
// the body's, sum(u) + M V, must change by the impulse of gravity, -M G t e_y (Newton's third
// law: the immersed boundary gives the fluid the force it takes from the body, eq. A.20).
// This checks the sign and the size of the force in the body's equation of motion
// (body/free_body.hpp). The explicit integrator applies each force one step late (AB2 on F^n
// for the step to n + 1), so the budget closes to about one step's force over the run:
// within 1 % of the gravity impulse here. 2 ranks, the fine block following the body.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "support/mpi_world.hpp"
#include "winglbm/app/plan.hpp"
#include "winglbm/app/simulation.hpp"

using namespace winglbm;

TEST(MomentumBudget, FluidPlusBodyMomentumChangesByTheImpulseOfGravity) {
  const std::string input = R"(
[case]
name = "momentum_budget"
model = "flapping"
[flow]
Re = 200
[body]
free = true
N_M = 3.36
Fr = 1.0
[grid]
L_cells = 8
domain_L = 8
fine_L = 4
height_L = 4
[time]
period_steps = 400
periods = 1
[boundary]
x = "periodic"
y = "periodic"
z = "periodic"
)";
  const RunPlan plan = plan_run(parse_config(input, "momentum_budget"), test::world_size());
  Simulation<double> sim(MPI_COMM_WORLD, plan);
  sim.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  const double M = plan.free_flight->mass, G = plan.free_flight->gravity;
  // Fluid momentum in fine cell volumes at dt = 1; the body's M V in the same units.
  const Eigen::Vector3d fluid_start = sim.fluid_momentum();
  const Eigen::Vector3d start = fluid_start + M * sim.free_body()->state().velocity;
  const int steps = 240;
  while (sim.step() < steps) sim.advance();
  const Eigen::Vector3d fluid = sim.fluid_momentum() - fluid_start;
  const Eigen::Vector3d change = fluid + M * sim.free_body()->state().velocity - start;
  const Eigen::Vector3d impulse(0, -M * G * steps, 0);
  const double error = (change - impulse).norm() / impulse.norm();
  if (test::world_rank() == 0)
    std::printf(
        "after %d steps: momentum change (%.4f, %.4f, %.4f) of which the fluid's "
        "(%.4f, %.4f, %.4f); gravity impulse %.4f; relative error %.2e; %lld block "
        "shifts\n",
        steps, change.x(), change.y(), change.z(), fluid.x(), fluid.y(), fluid.z(), impulse.y(),
        error, sim.block_shifts().shifts);
  EXPECT_GT(sim.block_shifts().shifts, 0);
  // The fluid carries a good part of the budget (a wrong sign or size of the coupling force
  // would show as an error of twice or a multiple of its share).
  EXPECT_GT(fluid.norm(), 0.1 * impulse.norm());
  EXPECT_LT(error, 0.01);
}
