#include "pybullet_capi.hpp"

#include <dlfcn.h>
#include <elf.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <type_traits>

namespace dexhand::python {

namespace {

// The declarations of PhysicsClientC_API.h and SharedMemoryPublic.h that are used (stable
// across pybullet 2.x and 3.x).
using Client = void*;
using Command = void*;
using Status = void*;

struct ContactPointData {
  int contact_flags;
  int body_a, body_b, link_a, link_b;
  double position_on_a[3];
  double position_on_b[3];
  double normal_on_b[3];
  double distance;
  double normal_force;
  double friction1, friction2;
  double dir1[3], dir2[3];
};

struct ContactInformation {
  int count;
  ContactPointData* points;
};

// A symbol's value in the ELF file's full symbol table (.symtab, which holds local symbols
// too; the dynamic table has only the exported ones), or 0.
std::uint64_t symtab_value(const std::string& path, const char* wanted) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return 0;
  Elf64_Ehdr eh{};
  if (!f.read(reinterpret_cast<char*>(&eh), sizeof eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 ||
      eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_shentsize != sizeof(Elf64_Shdr)) {
    return 0;
  }
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  f.seekg(static_cast<std::streamoff>(eh.e_shoff));
  if (!f.read(reinterpret_cast<char*>(sections.data()),
              static_cast<std::streamsize>(sections.size() * sizeof(Elf64_Shdr)))) {
    return 0;
  }
  for (const Elf64_Shdr& s : sections) {
    if (s.sh_type != SHT_SYMTAB || s.sh_link >= sections.size() || s.sh_entsize != sizeof(Elf64_Sym)) continue;
    const Elf64_Shdr& strtab = sections[s.sh_link];
    std::vector<char> names(strtab.sh_size);
    std::vector<Elf64_Sym> syms(s.sh_size / sizeof(Elf64_Sym));
    f.seekg(static_cast<std::streamoff>(strtab.sh_offset));
    f.read(names.data(), static_cast<std::streamsize>(names.size()));
    f.seekg(static_cast<std::streamoff>(s.sh_offset));
    f.read(reinterpret_cast<char*>(syms.data()), static_cast<std::streamsize>(syms.size() * sizeof(Elf64_Sym)));
    if (!f) return 0;
    for (const Elf64_Sym& sym : syms) {
      if (sym.st_name < names.size() && std::strcmp(names.data() + sym.st_name, wanted) == 0) return sym.st_value;
    }
  }
  return 0;
}

}  // namespace

struct PybulletCapi::Api {
  int (*can_submit)(Client);
  Status (*submit)(Client, Command);
  int (*status_type)(Status);
  Command (*actual_state_init)(Client, int);
  int (*actual_state)(Status, int*, int*, int*, const double**, const double**, const double**, const double**);
  Command (*contacts_init)(Client);
  void (*contacts_filter_a)(Command, int);
  void (*contacts_filter_b)(Command, int);
  void (*contacts)(Client, ContactInformation*);
  Command (*joint_control_init)(Client, int, int);
  int (*set_torque)(Command, int, double);
  Command (*step_init)(Client);
  Client* clients = nullptr;  // pybullet.c's sPhysicsClients1
  int clients_size = 1024;    // MAX_PHYSICS_CLIENTS

  static const Api& of(const std::string& module_path);
};

const PybulletCapi::Api& PybulletCapi::Api::of(const std::string& module_path) {
  // Once per module file: reading the symbol table takes milliseconds.
  static std::mutex mutex;
  static std::map<std::string, Api> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(module_path); it != cache.end()) return it->second;

  const std::string where = "pybullet C API (" + module_path + "): ";
  void* lib = dlopen(module_path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (!lib) throw std::runtime_error(where + "the module is not loaded (import pybullet first)");
  Api api{};
  auto fn = [&](auto& slot, const char* name) {
    void* p = dlsym(lib, name);
    if (!p) throw std::runtime_error(where + "no exported " + name);
    slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(p);
  };
  fn(api.can_submit, "b3CanSubmitCommand");
  fn(api.submit, "b3SubmitClientCommandAndWaitStatus");
  fn(api.status_type, "b3GetStatusType");
  fn(api.actual_state_init, "b3RequestActualStateCommandInit");
  fn(api.actual_state, "b3GetStatusActualState");
  fn(api.contacts_init, "b3InitRequestContactPointInformation");
  fn(api.contacts_filter_a, "b3SetContactFilterBodyA");
  fn(api.contacts_filter_b, "b3SetContactFilterBodyB");
  fn(api.contacts, "b3GetContactPointInformation");
  fn(api.joint_control_init, "b3JointControlCommandInit2");
  fn(api.set_torque, "b3JointControlSetDesiredForceTorque");
  fn(api.step_init, "b3InitStepSimulationCommand");

  // Load address of the module: an exported function's address less its symbol value;
  // the same offset must hold for a second one, or the arithmetic is wrong.
  const std::uint64_t submit_value = symtab_value(module_path, "b3SubmitClientCommandAndWaitStatus");
  const std::uint64_t step_value = symtab_value(module_path, "b3InitStepSimulationCommand");
  const std::uint64_t clients_value = symtab_value(module_path, "sPhysicsClients1");
  if (!submit_value || !step_value || !clients_value) {
    throw std::runtime_error(where + "the module has no symbol table with sPhysicsClients1 (stripped?)");
  }
  const auto base = reinterpret_cast<std::uintptr_t>(reinterpret_cast<void*>(api.submit)) - submit_value;
  if (base + step_value != reinterpret_cast<std::uintptr_t>(reinterpret_cast<void*>(api.step_init))) {
    throw std::runtime_error(where + "the symbol table does not match the loaded module");
  }
  api.clients = reinterpret_cast<Client*>(base + clients_value);
  return cache.emplace(module_path, api).first->second;
}

PybulletCapi::PybulletCapi(const std::string& module_path, int client, int torque_control)
    : api_(&Api::of(module_path)), torque_control_(torque_control) {
  if (client < 0 || client >= api_->clients_size || !api_->clients[client] ||
      !api_->can_submit(api_->clients[client])) {
    throw std::runtime_error("pybullet C API: client " + std::to_string(client) + " is not connected");
  }
  client_ = api_->clients[client];
  // The status type of a completed contact query, learnt from one (no filter: valid).
  contacts_done_ = api_->status_type(api_->submit(client_, api_->contacts_init(client_)));
}

void PybulletCapi::set_bodies(int hand, const std::vector<int>& q_index, const std::vector<int>& u_index,
                              int object) {
  if (q_index.size() != kNumJoints || u_index.size() != kNumJoints) {
    throw std::invalid_argument("PybulletCapi.set_bodies: need 16 q and 16 u indices");
  }
  hand_ = hand;
  object_ = object;
  for (int i = 0; i < kNumJoints; ++i) {
    q_index_[static_cast<std::size_t>(i)] = q_index[static_cast<std::size_t>(i)];
    u_index_[static_cast<std::size_t>(i)] = u_index[static_cast<std::size_t>(i)];
  }
}

PybulletCapi::ActualState PybulletCapi::actual_state(int body) const {
  ActualState st;
  const double *frame = nullptr, *reaction = nullptr;
  int id = -1;
  if (!api_->actual_state(api_->submit(client_, api_->actual_state_init(client_, body)), &id, &st.nq, &st.nu,
                          &frame, &st.q, &st.qd, &reaction)) {
    throw std::runtime_error("pybullet C API: reading body " + std::to_string(body) + "'s state failed");
  }
  return st;
}

void PybulletCapi::joint_states(JointVector& q, JointVector& qd) const {
  const ActualState st = actual_state(hand_);
  for (int i = 0; i < kNumJoints; ++i) {
    const int qi = q_index_[static_cast<std::size_t>(i)], ui = u_index_[static_cast<std::size_t>(i)];
    if (qi < 0 || qi >= st.nq || ui < 0 || ui >= st.nu) throw std::runtime_error("pybullet C API: joint index out of range");
    q[i] = st.q[qi];
    qd[i] = st.qd[ui];
  }
}

void PybulletCapi::base_state(int body, Eigen::Vector3d& position, Eigen::Vector4d& orientation_xyzw,
                              Eigen::Vector3d& linear, Eigen::Vector3d& angular) const {
  const ActualState st = actual_state(body);
  if (st.nq < 7 || st.nu < 6) {
    throw std::runtime_error("pybullet C API: body " + std::to_string(body) + " has no free base");
  }
  // pybullet.c: position actualStateQ[0..2], orientation [3..6]; velocity actualStateQdot[0..5].
  position = Eigen::Vector3d(st.q[0], st.q[1], st.q[2]);
  orientation_xyzw = Eigen::Vector4d(st.q[3], st.q[4], st.q[5], st.q[6]);
  linear = Eigen::Vector3d(st.qd[0], st.qd[1], st.qd[2]);
  angular = Eigen::Vector3d(st.qd[3], st.qd[4], st.qd[5]);
}

int PybulletCapi::contact_points(sim::ContactPoint* out, int max) const {
  Command cmd = api_->contacts_init(client_);
  api_->contacts_filter_a(cmd, hand_);
  api_->contacts_filter_b(cmd, object_);
  if (api_->status_type(api_->submit(client_, cmd)) != contacts_done_) {
    throw std::runtime_error("pybullet C API: the contact query failed");
  }
  ContactInformation info{0, nullptr};
  api_->contacts(client_, &info);
  const int n = std::min(info.count, max);
  for (int i = 0; i < n; ++i) {
    const ContactPointData& c = info.points[i];
    sim::ContactPoint& p = out[i];
    p.link = c.link_a;
    p.position_on_b = Eigen::Vector3d(c.position_on_b[0], c.position_on_b[1], c.position_on_b[2]);
    p.normal_on_b = Eigen::Vector3d(c.normal_on_b[0], c.normal_on_b[1], c.normal_on_b[2]);
    p.normal_force = c.normal_force;
    p.friction1 = c.friction1;
    p.dir1 = Eigen::Vector3d(c.dir1[0], c.dir1[1], c.dir1[2]);
    p.friction2 = c.friction2;
    p.dir2 = Eigen::Vector3d(c.dir2[0], c.dir2[1], c.dir2[2]);
  }
  return info.count;
}

void PybulletCapi::torques_and_step(const JointVector& tau, int substeps) const {
  for (int s = 0; s < substeps; ++s) {
    Command cmd = api_->joint_control_init(client_, hand_, torque_control_);
    for (int i = 0; i < kNumJoints; ++i) api_->set_torque(cmd, u_index_[static_cast<std::size_t>(i)], tau[i]);
    api_->submit(client_, cmd);
    api_->submit(client_, api_->step_init(client_));
  }
}

}  // namespace dexhand::python
