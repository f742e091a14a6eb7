#include "ambsynth/study/config_tree.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace ambsynth {

namespace fs = std::filesystem;

ConfigNode ConfigNode::Null(SourceMark mark) {
  ConfigNode n;
  n.mark_ = std::move(mark);
  return n;
}
ConfigNode ConfigNode::Scalar(std::string value, SourceMark mark) {
  ConfigNode n;
  n.kind_ = Kind::kScalar;
  n.scalar_ = std::move(value);
  n.mark_ = std::move(mark);
  return n;
}
ConfigNode ConfigNode::Map(SourceMark mark) {
  ConfigNode n;
  n.kind_ = Kind::kMap;
  n.mark_ = std::move(mark);
  return n;
}
ConfigNode ConfigNode::Seq(SourceMark mark) {
  ConfigNode n;
  n.kind_ = Kind::kSeq;
  n.mark_ = std::move(mark);
  return n;
}

const ConfigNode* ConfigNode::Find(const std::string& key) const {
  for (const auto& [k, v] : entries_)
    if (k == key) return &v;
  return nullptr;
}
ConfigNode* ConfigNode::FindMutable(const std::string& key) {
  for (auto& [k, v] : entries_)
    if (k == key) return &v;
  return nullptr;
}
const SourceMark* ConfigNode::KeyMark(const std::string& key) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].first == key) return &key_marks_[i];
  return nullptr;
}
void ConfigNode::Set(const std::string& key, ConfigNode value, SourceMark key_mark) {
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == key) {
      entries_[i].second = std::move(value);
      key_marks_[i] = std::move(key_mark);
      return;
    }
  }
  entries_.emplace_back(key, std::move(value));
  key_marks_.push_back(std::move(key_mark));
}
void ConfigNode::Erase(const std::string& key) {
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == key) {
      entries_.erase(entries_.begin() + static_cast<long>(i));
      key_marks_.erase(key_marks_.begin() + static_cast<long>(i));
      return;
    }
  }
}

std::string ConfigNode::Describe() const {
  switch (kind_) {
    case Kind::kNull:
      return "null";
    case Kind::kScalar:
      return scalar_;
    case Kind::kMap:
      return "{...}";
    case Kind::kSeq:
      return "[...]";
  }
  return "";
}

namespace {
void AppendCanonical(const ConfigNode& n, std::string* out) {
  switch (n.kind()) {
    case ConfigNode::Kind::kNull:
      *out += '~';
      return;
    case ConfigNode::Kind::kScalar:
      *out += 's' + std::to_string(n.scalar().size()) + ':' + n.scalar();
      return;
    case ConfigNode::Kind::kMap:
      *out += '{';
      for (const auto& [k, v] : n.entries()) {
        *out += std::to_string(k.size()) + ':' + k;
        AppendCanonical(v, out);
      }
      *out += '}';
      return;
    case ConfigNode::Kind::kSeq:
      *out += '[';
      for (const auto& v : n.items()) AppendCanonical(v, out);
      *out += ']';
      return;
  }
}
}  // namespace

std::string CanonicalText(const ConfigNode& node) {
  std::string out;
  AppendCanonical(node, &out);
  return out;
}

namespace {

SourceMark MarkOf(const YAML::Mark& m, const std::string& file) {
  return SourceMark{file, m.line + 1, m.column + 1};
}

struct LoadContext {
  std::vector<std::string> stack;  // canonical paths being loaded (cycle check)
};

ConfigNode Convert(const YAML::Node& node, const std::string& file, const std::string& base_dir,
                   LoadContext* ctx);

ConfigNode LoadFileImpl(const std::string& path, const SourceMark& from, LoadContext* ctx);

// Recursively merges `over` into `base` (mapping keys of `over` win).
void MergeInto(ConfigNode* base, const ConfigNode& over) {
  for (const auto& [key, value] : over.entries()) {
    ConfigNode* existing = base->FindMutable(key);
    const SourceMark* km = over.KeyMark(key);
    if (existing && existing->IsMap() && value.IsMap()) {
      MergeInto(existing, value);
    } else {
      base->Set(key, value, km ? *km : value.mark());
    }
  }
}

ConfigNode Convert(const YAML::Node& node, const std::string& file, const std::string& base_dir,
                   LoadContext* ctx) {
  SourceMark mark = MarkOf(node.Mark(), file);
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return ConfigNode::Null(mark);
    case YAML::NodeType::Scalar:
      return ConfigNode::Scalar(node.Scalar(), mark);
    case YAML::NodeType::Sequence: {
      ConfigNode seq = ConfigNode::Seq(mark);
      for (const auto& item : node) {
        // A null item ("-" alone, "~") keeps its position, so that the error
        // about it still names file:line:col.
        if (item.IsNull()) {
          seq.Append(ConfigNode::Scalar("", MarkOf(item.Mark(), file)));
        } else {
          seq.Append(Convert(item, file, base_dir, ctx));
        }
      }
      return seq;
    }
    case YAML::NodeType::Map: {
      ConfigNode map = ConfigNode::Map(mark);
      std::set<std::string> seen;
      const YAML::Node* include = nullptr;
      YAML::Node include_node;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
          throw InputError(MarkOf(kv.first.Mark(), file), "mapping keys must be plain names");
        }
        std::string key = kv.first.Scalar();
        SourceMark key_mark = MarkOf(kv.first.Mark(), file);
        if (!seen.insert(key).second) {
          throw InputError(key_mark, "duplicate key", key,
                           kv.second.IsScalar() ? kv.second.Scalar() : std::string());
        }
        if (key == "include") {
          include_node = kv.second;
          include = &include_node;
          if (!include_node.IsScalar()) {
            throw InputError(key_mark, "include expects a file path", key);
          }
          continue;
        }
        ConfigNode value = Convert(kv.second, file, base_dir, ctx);
        map.Set(key, std::move(value), key_mark);
      }
      if (include) {
        fs::path p = fs::path(include->Scalar());
        if (p.is_relative()) p = fs::path(base_dir) / p;
        std::error_code ec;
        if (!fs::is_regular_file(p, ec)) {
          throw InputError(
              MarkOf(include->Mark(), file),
              fmt::format("cannot open included file '{}'", p.lexically_normal().string()),
              "include", include->Scalar());
        }
        ConfigNode base =
            LoadFileImpl(p.lexically_normal().string(), MarkOf(include->Mark(), file), ctx);
        if (!base.IsMap()) {
          throw InputError(MarkOf(include->Mark(), file), "included file is not a mapping",
                           "include", include->Scalar());
        }
        MergeInto(&base, map);
        return base;
      }
      return map;
    }
  }
  return ConfigNode();
}

ConfigNode ParseText(const std::string& text, const std::string& file, const std::string& base_dir,
                     LoadContext* ctx) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // The offending value is the source line the parser stopped at.
    std::string line_text;
    if (e.mark.line >= 0) {
      std::istringstream lines(text);
      for (int i = 0; i <= e.mark.line; ++i) {
        if (!std::getline(lines, line_text)) {
          line_text.clear();
          break;
        }
      }
      const auto b = line_text.find_first_not_of(" \t\r");
      const auto t = line_text.find_last_not_of(" \t\r");
      line_text = b == std::string::npos ? std::string() : line_text.substr(b, t - b + 1);
    }
    throw InputError(MarkOf(e.mark, file), fmt::format("YAML syntax error: {}", e.msg), "",
                     line_text);
  }
  return Convert(root, file, base_dir, ctx);
}

ConfigNode LoadFileImpl(const std::string& path, const SourceMark& from, LoadContext* ctx) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError(from, "cannot open file", "", path);
  }
  std::string canonical = fs::weakly_canonical(path, ec).string();
  if (std::find(ctx->stack.begin(), ctx->stack.end(), canonical) != ctx->stack.end()) {
    throw InputError(from, "include cycle", "include", path);
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  ctx->stack.push_back(canonical);
  std::string base_dir = fs::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";
  ConfigNode node = ParseText(ss.str(), path, base_dir, ctx);
  ctx->stack.pop_back();
  return node;
}

bool IsIndex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

}  // namespace

ConfigNode LoadConfigFile(const std::string& path) {
  LoadContext ctx;
  return LoadFileImpl(path, SourceMark{path, 0, 0}, &ctx);
}

ConfigNode LoadConfigString(const std::string& text, const std::string& name,
                            const std::string& base_dir) {
  LoadContext ctx;
  return ParseText(text, name, base_dir, &ctx);
}

void ApplyOverride(ConfigNode* root, const std::string& assignment) {
  auto eq = assignment.find('=');
  SourceMark cl{"<command line>", 0, 0};
  if (eq == std::string::npos || eq == 0) {
    throw InputError(cl, "--set expects PATH=VALUE", "--set", assignment);
  }
  ApplyOverride(root, assignment.substr(0, eq), assignment.substr(eq + 1));
}

void ApplyOverride(ConfigNode* root, const std::string& path, const std::string& value) {
  SourceMark cl{"<command line>", 0, 0};
  std::vector<std::string> parts = SplitPath(path);
  ConfigNode* node = root;
  std::string walked;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (part.empty()) throw InputError(cl, "empty segment in override path", "--set", path);
    bool last = (i + 1 == parts.size());
    if (part == "*") {
      // Wildcard: the rest of the path in every element of this list or
      // mapping (e.g. model.bearings.*.actuator.turns).
      std::vector<ConfigNode*> children;
      if (node->IsSeq())
        for (auto& item : node->mutable_items()) children.push_back(&item);
      if (node->IsMap())
        for (auto& entry : node->mutable_entries()) children.push_back(&entry.second);
      if (children.empty())
        throw InputError(cl,
                         fmt::format("override path does not resolve: '*' after '{}' needs a "
                                     "non-empty list or mapping",
                                     walked),
                         "--set", path);
      std::string rest;
      for (size_t k = i + 1; k < parts.size(); ++k) rest += (rest.empty() ? "" : ".") + parts[k];
      for (ConfigNode* child : children) {
        if (rest.empty()) {
          if (child->IsMap() || child->IsSeq())
            throw InputError(cl, "override path names a mapping or list, not a scalar", "--set",
                             path);
          *child = ConfigNode::Scalar(value, cl);
        } else {
          ApplyOverride(child, rest, value);
        }
      }
      return;
    }
    if (node->IsMap()) {
      ConfigNode* child = node->FindMutable(part);
      if (!child) {
        // Missing keys (and missing intermediate mappings) are created; the
        // strict schema then rejects a misspelt one with a "did you mean".
        if (last) {
          node->Set(part, ConfigNode::Scalar(value, cl), cl);
          return;
        }
        node->Set(part, ConfigNode::Map(cl), cl);
        child = node->FindMutable(part);
      }
      node = child;
    } else if (node->IsSeq()) {
      ConfigNode* child = nullptr;
      if (IsIndex(part)) {
        // Longer digit strings cannot index a list (and would overflow stoul).
        const size_t idx = part.size() <= 9 ? std::stoul(part) : node->items().size();
        if (idx < node->items().size()) child = &node->mutable_items()[idx];
      } else {
        for (auto& item : node->mutable_items()) {
          const ConfigNode* name = item.IsMap() ? item.Find("name") : nullptr;
          if (name && name->IsScalar() && name->scalar() == part) child = &item;
        }
      }
      if (!child) {
        throw InputError(cl,
                         fmt::format("override path does not resolve: '{}' is not an index or "
                                     "element name of the list '{}'",
                                     part, walked),
                         "--set", path);
      }
      node = child;
    } else {
      throw InputError(cl, fmt::format("override path does not resolve: '{}' is a scalar", walked),
                       "--set", path);
    }
    walked += (walked.empty() ? "" : ".") + part;
  }
  if (node->IsMap() || node->IsSeq()) {
    throw InputError(cl, "override path names a mapping or list, not a scalar", "--set", path);
  }
  *node = ConfigNode::Scalar(value, cl);
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int ca = std::tolower(static_cast<unsigned char>(a[i - 1]));
      const int cb = std::tolower(static_cast<unsigned char>(b[j - 1]));
      int sub = prev[j - 1] + (ca == cb ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    int d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  int limit = std::max<int>(2, static_cast<int>(word.size()) / 3);
  if (best_d <= limit) return best;
  // A truncated key ("saturation_flux" for "saturation_flux_density"): the one
  // candidate that starts with the word, if the word is not too short.
  if (word.size() >= 4) {
    std::string prefixed;
    for (const auto& c : candidates) {
      if (c.size() > word.size() && c.compare(0, word.size(), word) == 0) {
        if (!prefixed.empty()) return std::string();
        prefixed = c;
      }
    }
    return prefixed;
  }
  return std::string();
}

}  // namespace ambsynth
