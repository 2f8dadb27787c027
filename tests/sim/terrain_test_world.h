#pragma once
// A tiny ODE world for the terrain tests, independent of sim/'s robot world: gravity, a hash
// space, a contact group and a near callback that takes the terrain's contact surfaces.

#include <memory>

#include <ode/ode.h>

#include "sim/terrain.h"

namespace surefoot::sim::testing {

inline constexpr double kDt = 0.001;  // s, the simulator's 1 kHz

class TestWorld {
 public:
  TestWorld() {
    dInitODE2(0);
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0.0, 0.0, -9.81);
    dWorldSetQuickStepNumIterations(world_, 50);
    space_ = dHashSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
  }
  TestWorld(const TestWorld&) = delete;
  TestWorld& operator=(const TestWorld&) = delete;
  ~TestWorld() {
    terrain_.reset();
    for (dGeomID g : extra_geoms_) dGeomDestroy(g);
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);
    dWorldDestroy(world_);
    dCloseODE();
  }

  Terrain& Build(const TerrainSpec& spec, std::uint64_t seed) {
    terrain_ = Terrain::Build(spec, seed, world_, space_);
    return *terrain_;
  }

  // A free box of `mass` kg and edge `edge` m with its centre at (x, y, z).
  dBodyID AddBox(double mass, double edge, double x, double y, double z) {
    dBodyID body = dBodyCreate(world_);
    dMass m;
    dMassSetBoxTotal(&m, mass, edge, edge, edge);
    dBodySetMass(body, &m);
    dBodySetPosition(body, x, y, z);
    dGeomID geom = dCreateBox(space_, edge, edge, edge);
    dGeomSetBody(geom, body);
    extra_geoms_.push_back(geom);
    return body;
  }

  void Step() {
    terrain_->PreStep(kDt);
    StepWorldOnly();
  }
  // Collision and integration without the terrain's PreStep.
  void StepWorldOnly() {
    dSpaceCollide(space_, this, &TestWorld::Near);
    dWorldQuickStep(world_, kDt);
    dJointGroupEmpty(contacts_);
  }
  void Run(double seconds) {
    const int steps = static_cast<int>(seconds / kDt + 0.5);
    for (int i = 0; i < steps; ++i) Step();
  }

  dWorldID world() const { return world_; }
  dSpaceID space() const { return space_; }
  Terrain& terrain() { return *terrain_; }

 private:
  static void Near(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<TestWorld*>(data);
    dBodyID body_a = dGeomGetBody(a);
    dBodyID body_b = dGeomGetBody(b);
    if (body_a == nullptr && body_b == nullptr) return;
    if (body_a != nullptr && body_b != nullptr && dAreConnectedExcluding(body_a, body_b, dJointTypeContact)) return;
    constexpr int kMaxContacts = 8;
    dContact contact[kMaxContacts];
    const int n = dCollide(a, b, kMaxContacts, &contact[0].geom, sizeof(dContact));
    const ContactSurface* surface = self->terrain_->FindSurface(a);
    if (surface == nullptr) surface = self->terrain_->FindSurface(b);
    const ContactSurface rigid{};
    for (int i = 0; i < n; ++i) {
      contact[i].surface = MakeSurfaceParameters(surface != nullptr ? *surface : rigid, kDt, n);
      dJointID joint = dJointCreateContact(self->world_, self->contacts_, &contact[i]);
      dJointAttach(joint, body_a, body_b);
    }
  }

  dWorldID world_;
  dSpaceID space_;
  dJointGroupID contacts_;
  std::unique_ptr<Terrain> terrain_;
  std::vector<dGeomID> extra_geoms_;
};

}  // namespace surefoot::sim::testing
