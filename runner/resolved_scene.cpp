#include "resolved_scene.hpp"

#include <filesystem>

#include "gransweep/sha256.hpp"

namespace gransweep::runner {
namespace {

using Json = nlohmann::json;

Json vec3(const Vec3& v) {
  return Json::array({v[0], v[1], v[2]});
}

Json contact_json(const ContactParams& c) {
  return {{"kn", c.kn},     {"ks", c.ks},       {"kr", c.kr},
          {"ktw", c.ktw},   {"er", c.er},       {"mu_p", c.mu_p},
          {"mu_r", c.mu_r}, {"mu_tw", c.mu_tw}, {"damping", c.damping}};
}

// dt and dt_safety exclude each other in a scene: the explicit step wins.
void put_step(Json& obj, const TimeControl& t) {
  if (t.dt) {
    obj["dt"] = *t.dt;
  } else {
    obj["dt_safety"] = t.dt_safety;
  }
}

Json free_json(const Scene& s) {
  Json particles = Json::array();
  for (const ParticleInit& p : s.particles) {
    particles.push_back({{"x", vec3(p.x)}, {"v", vec3(p.v)}, {"w", vec3(p.w)}, {"r", p.r}});
  }
  Json time = {{"duration", s.time.duration}};
  put_step(time, s.time);
  return {{"kind", s.kind},
          {"box",
           {{"size", vec3(s.box.size)},
            {"periodic", {s.box.periodic[0], s.box.periodic[1], s.box.periodic[2]}}}},
          {"density", s.density},
          {"contact", contact_json(s.contact)},
          {"particles", particles},
          {"numerics",
           {{"skin", s.numerics.skin},
            {"max_overlap", s.numerics.max_overlap},
            {"rotational_inertia_scale", s.numerics.rotational_inertia_scale}}},
          {"time", time},
          {"output", {{"final_state", s.output.final_state}}}};
}

Json shear_json(const Scene& s) {
  const SpecimenSpec& sp = s.specimen;
  const Preparation& p = sp.preparation;
  Json fractions = Json::array();
  for (const SizeFraction& f : sp.fractions) {
    fractions.push_back({{"radius_um", f.radius_um}, {"count", f.count}});
  }
  Json specimen = {{"box_mm", vec3(sp.box_mm)},
                   {"fractions", fractions},
                   {"scale", sp.scale},
                   {"density", s.density},
                   {"seed", sp.seed},
                   {"preparation",
                    {{"mu_p", p.mu_p},
                     {"mu_r", p.mu_r},
                     {"local_damping", p.local_damping},
                     {"initial_fraction", p.initial_fraction},
                     {"max_compression_rate", p.max_compression_rate},
                     {"stress_tolerance", p.stress_tolerance},
                     {"unbalanced_force_ratio", p.unbalanced_force_ratio},
                     {"kinetic_ratio", p.kinetic_ratio},
                     {"max_steps", p.max_steps}}}};
  if (!sp.file.empty()) {
    std::filesystem::path file(sp.file);
    if (file.is_relative() && !s.source_dir.empty()) file = s.source_dir / file;
    specimen["file"] = std::filesystem::absolute(file).lexically_normal().string();
  }
  const Loading& l = s.loading;
  Json numerics = {{"skin", s.numerics.skin},
                   {"max_overlap", s.numerics.max_overlap},
                   {"rotational_inertia_scale", s.numerics.rotational_inertia_scale},
                   {"servo_gain", s.numerics.servo_gain}};
  put_step(numerics, s.time);
  Json snapshots = Json::array();
  for (double at : s.output.snapshots_at_strain) snapshots.push_back(at);
  return {{"kind", s.kind},
          {"contact", contact_json(s.contact)},
          {"specimen", specimen},
          {"loading",
           {{"normal_stress_kpa", l.normal_stress_kpa},
            {"mode", l.mode},
            {"shear_velocity", l.shear_velocity},
            {"max_strain", l.max_strain},
            {"strain_amplitude", l.strain_amplitude},
            {"cycles", l.cycles},
            {"steady_from", l.steady_from}}},
          {"numerics", numerics},
          {"output",
           {{"final_state", s.output.final_state},
            {"every_strain", s.output.every_strain},
            {"snapshots_at_strain", snapshots},
            {"checkpoint_every_steps", s.output.checkpoint_every_steps},
            {"checkpoint_every_minutes", s.output.checkpoint_every_minutes}}}};
}

}  // namespace

Json resolved_scene_json(const Scene& scene) {
  return scene.kind == "simple_shear" ? shear_json(scene) : free_json(scene);
}

Json preparation_scene_json(const Scene& scene) {
  if (scene.kind != "simple_shear" || !scene.specimen.file.empty()) return nullptr;
  Scene prep = scene;
  prep.contact.mu_p = scene.specimen.preparation.mu_p;
  prep.contact.mu_r = scene.specimen.preparation.mu_r;
  prep.contact.mu_tw = scene.specimen.preparation.mu_r;
  prep.loading = Loading{};
  prep.loading.normal_stress_kpa = scene.loading.normal_stress_kpa;
  prep.output = OutputControl{};
  Json out = shear_json(prep);
  out.erase("output");
  return out;
}

std::string canonical_scene_text(const Scene& scene) {
  return resolved_scene_json(scene).dump();
}

std::string scene_hash(const Scene& scene) {
  return sha256_hex(canonical_scene_text(scene));
}

}  // namespace gransweep::runner
