#include "adcc/wire/scene_info.h"

#include <limits>

#include "adcc/base/errors.h"
#include "adcc/wire/dds.h"

namespace adcc::wire {

SceneInfoMessage::SceneInfoMessage(const CompiledScene& scene, int state) {
  CopyBounded(info_.scene_id, scene.id().hex());
  info_.state = state;
  CopyBounded(info_.name, std::string(scene.name()));
  info_.dof = static_cast<uint32_t>(scene.dof());
  const double inf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < scene.dof(); ++i) {
    joints_.emplace_back();
    CopyBounded(joints_.back().data(), 257, std::string(scene.dof_name(i)));
    const auto& d = scene.dofs()[i];
    lower_.push_back(d.continuous ? -inf : d.lower);
    upper_.push_back(d.continuous ? inf : d.upper);
  }
  uint64_t triangles = 0;
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    objects_.emplace_back();
    CopyBounded(objects_.back().data(), 257, std::string(scene.object_name(i)));
    triangles += scene.objects()[i].triangle_count;
  }
  auto point = [](auto& seq, auto& storage) {
    seq._buffer = reinterpret_cast<decltype(seq._buffer)>(storage.data());
    seq._length = seq._maximum = static_cast<uint32_t>(storage.size());
    seq._release = false;
  };
  point(info_.joint_names, joints_);
  point(info_.object_names, objects_);
  point(info_.lower, lower_);
  point(info_.upper, upper_);
  info_.pairs = static_cast<uint32_t>(scene.pairs().size());
  info_.triangles = triangles;
  info_.bytes = scene.bytes().size();
}

RemoteScene FromWire(const adcc_wire_SceneInfo& w, const std::string& server_id) {
  // Peers are not trusted: the planners index limits by joint, so the lengths must agree.
  const std::string source = "scene info from server " + server_id;
  auto bad = [&](const std::string& field, const std::string& why) { return InputError(source, field, why); };
  const auto id = SceneId::FromHex(FromBounded(w.scene_id));
  if (!id) throw bad("scene_id", "not 64 hex digits");
  for (const auto& [field, n] : {std::pair<const char*, uint32_t>{"joint_names", w.joint_names._length},
                                 {"lower", w.lower._length},
                                 {"upper", w.upper._length}})
    if (n != w.dof) throw bad(field, std::to_string(n) + " entries, dof is " + std::to_string(w.dof));
  for (uint32_t i = 0; i < w.dof; ++i)
    if (!(w.lower._buffer[i] <= w.upper._buffer[i]))  // false for NaN too
      throw bad("lower/upper " + std::to_string(i), "not an interval");
  RemoteScene r;
  r.id = *id;
  r.server_id = server_id;
  r.state = w.state;
  r.name = PeerText(w.name);
  for (uint32_t i = 0; i < w.joint_names._length; ++i) r.joint_names.push_back(PeerText(w.joint_names._buffer[i]));
  for (uint32_t i = 0; i < w.object_names._length; ++i)
    r.object_names.push_back(PeerText(w.object_names._buffer[i]));
  r.lower = Eigen::Map<const VecX>(w.lower._buffer, w.lower._length);
  r.upper = Eigen::Map<const VecX>(w.upper._buffer, w.upper._length);
  r.pairs = w.pairs;
  r.triangles = w.triangles;
  r.bytes = w.bytes;
  return r;
}

}  // namespace adcc::wire
