#include "io/model_json.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "io/atomic_file.h"

namespace dvm::io {
namespace {

using Json = nlohmann::ordered_json;

// Errors inside the parse carry the key path; the caller prefixes the file name.
[[noreturn]] void Bad(const std::string& key, const std::string& what) {
  throw std::invalid_argument(key + ": " + what);
}

void OnlyKeys(const Json& object, const std::string& key, std::initializer_list<const char*> allowed) {
  if (!object.is_object()) Bad(key, "must be an object");
  for (const auto& item : object.items()) {
    const bool known = std::any_of(allowed.begin(), allowed.end(),
                                   [&](const char* a) { return item.key() == a; });
    if (!known) Bad(key.empty() ? item.key() : key + "." + item.key(), "unknown key");
  }
}

const Json& Field(const Json& object, const std::string& key, const char* name) {
  auto it = object.find(name);
  if (it == object.end()) Bad(key + "." + name, "missing");
  return *it;
}

double Number(const Json& object, const std::string& key, const char* name) {
  const Json& value = Field(object, key, name);
  if (!value.is_number()) Bad(key + "." + name, "must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) Bad(key + "." + name, "must be finite");
  return x;
}

std::string String(const Json& object, const std::string& key, const char* name) {
  const Json& value = Field(object, key, name);
  if (!value.is_string()) Bad(key + "." + name, "must be a string");
  return value.get<std::string>();
}

model::SilenceSide ParseSide(const Json& j, const std::string& key) {
  OnlyKeys(j, key, {"alpha", "theta", "offset_ms"});
  return {Number(j, key, "alpha"), Number(j, key, "theta"), Number(j, key, "offset_ms")};
}

model::TrainingInfo ParseTraining(const Json& j) {
  const std::string key = "training";
  if (!j.is_object()) Bad(key, "must be an object");
  model::TrainingInfo info;
  for (const auto& item : j.items()) {
    const std::string& name = item.key();
    const Json& value = item.value();
    if (name == "solver") {
      info.solver = String(j, key, "solver");
    } else if (name == "rmse_mw") {
      info.rmse_mw = Number(j, key, "rmse_mw");
    } else if (name == "dvm_version") {
      info.dvm_version = String(j, key, "dvm_version");
    } else if (name == "corpus") {
      info.corpus_json = value.dump();
    } else if (name == "stages") {
      if (!value.is_array()) Bad("training.stages", "must be an array");
      for (size_t i = 0; i < value.size(); ++i) {
        const std::string stage_key = "training.stages[" + std::to_string(i) + "]";
        OnlyKeys(value[i], stage_key, {"name", "rmse_mw", "seconds"});
        info.stages.push_back({String(value[i], stage_key, "name"),
                               Number(value[i], stage_key, "rmse_mw"),
                               Number(value[i], stage_key, "seconds")});
      }
    } else if (name == "viseme_rmse_mw") {
      if (!value.is_object()) Bad("training.viseme_rmse_mw", "must be an object");
      for (const auto& v : value.items()) {
        info.viseme_rmse_mw[v.key()] = Number(value, "training.viseme_rmse_mw", v.key().c_str());
      }
    } else {
      info.extra_json[name] = value.dump();
    }
  }
  return info;
}

model::VisemeModel ParseModelJson(const Json& root) {
  OnlyKeys(root, "", {"format", "version", "parameters", "exponent_c", "silence", "visemes",
                      "closure", "training"});
  if (String(root, "model", "format") != "dvm-model") Bad("format", "must be \"dvm-model\"");
  const Json& version = Field(root, "model", "version");
  if (!version.is_number_integer() || version.get<int>() != 1) {
    Bad("version", "unsupported version " + version.dump() + " (this dvm reads version 1)");
  }

  model::VisemeModel m;
  const Json& parameters = Field(root, "model", "parameters");
  if (!parameters.is_array()) Bad("parameters", "must be an array of names");
  m.parameters.clear();
  for (const Json& p : parameters) {
    if (!p.is_string()) Bad("parameters", "must be an array of names");
    m.parameters.push_back(p.get<std::string>());
  }
  m.exponent_c = Number(root, "model", "exponent_c");

  const Json& silence = Field(root, "model", "silence");
  if (!silence.is_object()) Bad("silence", "must be an object");
  for (const auto& item : silence.items()) {
    const std::string key = "silence." + item.key();
    OnlyKeys(item.value(), key, {"target", "left", "right"});
    model::Silence s;
    s.target = Number(item.value(), key, "target");
    s.left = ParseSide(Field(item.value(), key, "left"), key + ".left");
    s.right = ParseSide(Field(item.value(), key, "right"), key + ".right");
    m.silence[item.key()] = s;
  }

  const Json& visemes = Field(root, "model", "visemes");
  if (!visemes.is_object()) Bad("visemes", "must be an object");
  for (const auto& item : visemes.items()) {
    const std::string key = "visemes." + item.key();
    if (!item.value().is_object()) Bad(key, "must be an object");
    model::VisemeEntry entry;
    for (const auto& p : item.value().items()) {
      const std::string pkey = key + "." + p.key();
      if (p.key() == "trained") {
        if (!p.value().is_boolean()) Bad(pkey, "must be true or false");
        entry.trained = p.value().get<bool>();
        continue;
      }
      if (std::find(m.parameters.begin(), m.parameters.end(), p.key()) == m.parameters.end()) {
        Bad(pkey, "unknown key (not a model parameter)");
      }
      OnlyKeys(p.value(), pkey, {"alpha", "theta_before", "theta_after", "offset_ms", "target"});
      entry.parameters[p.key()] = {Number(p.value(), pkey, "alpha"),
                                   Number(p.value(), pkey, "theta_before"),
                                   Number(p.value(), pkey, "theta_after"),
                                   Number(p.value(), pkey, "offset_ms"),
                                   Number(p.value(), pkey, "target")};
    }
    m.visemes[item.key()] = entry;
  }

  if (auto it = root.find("closure"); it != root.end()) {
    if (!it->is_array()) Bad("closure", "must be an array");
    for (size_t i = 0; i < it->size(); ++i) {
      const std::string key = "closure[" + std::to_string(i) + "]";
      const Json& rule = (*it)[i];
      OnlyKeys(rule, key, {"viseme", "parameter", "C", "window_ms"});
      m.closure.push_back({String(rule, key, "viseme"), String(rule, key, "parameter"),
                           Number(rule, key, "C"), Number(rule, key, "window_ms")});
    }
  }
  if (auto it = root.find("training"); it != root.end()) m.training = ParseTraining(*it);

  std::string why;
  if (!m.IsValid(&why)) throw std::invalid_argument(why);
  return m;
}

}  // namespace

model::VisemeModel ParseModel(const std::string& text, const std::string& source) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    const size_t byte = std::min(e.byte, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(byte ? byte - 1 : 0), '\n');
    throw std::invalid_argument(source + ":" + std::to_string(line) + ": not valid JSON (" +
                                e.what() + ")");
  }
  try {
    return ParseModelJson(root);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

model::VisemeModel ReadModel(const std::string& path) { return ParseModel(ReadFile(path), path); }

std::string FormatModel(const model::VisemeModel& m) {
  std::string why;
  if (!m.IsValid(&why)) throw std::invalid_argument("model is not valid: " + why);
  Json root;
  root["format"] = "dvm-model";
  root["version"] = 1;
  root["parameters"] = m.parameters;
  root["exponent_c"] = m.exponent_c;
  Json silence = Json::object();
  for (const std::string& p : m.parameters) {
    const model::Silence& s = m.silence.at(p);
    auto side = [](const model::SilenceSide& x) {
      Json j;
      j["alpha"] = x.alpha;
      j["theta"] = x.theta;
      j["offset_ms"] = x.offset_ms;
      return j;
    };
    silence[p] = {{"target", s.target}, {"left", side(s.left)}, {"right", side(s.right)}};
  }
  root["silence"] = silence;
  Json visemes = Json::object();
  for (const auto& [name, entry] : m.visemes) {
    Json v = Json::object();
    for (const std::string& p : m.parameters) {
      const model::Dominance& d = entry.parameters.at(p);
      v[p] = {{"alpha", d.alpha}, {"theta_before", d.theta_before},
              {"theta_after", d.theta_after}, {"offset_ms", d.offset_ms}, {"target", d.target}};
    }
    if (!entry.trained) v["trained"] = false;
    visemes[name] = v;
  }
  root["visemes"] = visemes;
  Json closure = Json::array();
  for (const auto& rule : m.closure) {
    closure.push_back({{"viseme", rule.viseme}, {"parameter", rule.parameter},
                       {"C", rule.ratio}, {"window_ms", rule.window_ms}});
  }
  root["closure"] = closure;
  if (m.training) {
    const model::TrainingInfo& t = *m.training;
    Json training;
    training["solver"] = t.solver;
    training["rmse_mw"] = t.rmse_mw;
    Json stages = Json::array();
    for (const auto& s : t.stages) {
      stages.push_back({{"name", s.name}, {"rmse_mw", s.rmse_mw}, {"seconds", s.seconds}});
    }
    training["stages"] = stages;
    training["corpus"] = Json::parse(t.corpus_json);
    training["dvm_version"] = t.dvm_version;
    if (!t.viseme_rmse_mw.empty()) {
      Json per = Json::object();
      for (const auto& [v, rmse] : t.viseme_rmse_mw) per[v] = rmse;
      training["viseme_rmse_mw"] = per;
    }
    for (const auto& [key, text] : t.extra_json) training[key] = Json::parse(text);
    root["training"] = training;
  }
  return root.dump(2) + "\n";
}

void WriteModel(const std::string& path, const model::VisemeModel& m) {
  WriteFileAtomically(path, FormatModel(m));
}

}  // namespace dvm::io
