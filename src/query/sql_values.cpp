#include "query/sql_values.h"

#include <algorithm>
#include <cstring>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "common/errors.h"
#include "query/mesh_value.h"

namespace bodyspace::query {
namespace {
constexpr char kNamedMagic[4] = {'B', 'S', 'N', 'A'};
}

SqlValue SqlValue::from(sqlite3_value* v) {
  SqlValue out;
  switch (sqlite3_value_type(v)) {
    case SQLITE_INTEGER:
      out.type = integer;
      out.i = sqlite3_value_int64(v);
      break;
    case SQLITE_FLOAT:
      out.type = real;
      out.r = sqlite3_value_double(v);
      break;
    case SQLITE_TEXT:
      out.type = text;
      out.s.assign(reinterpret_cast<const char*>(sqlite3_value_text(v)), static_cast<std::size_t>(sqlite3_value_bytes(v)));
      break;
    case SQLITE_BLOB: {
      out.type = blob;
      const int n = sqlite3_value_bytes(v);
      if (n > 0) out.s.assign(static_cast<const char*>(sqlite3_value_blob(v)), static_cast<std::size_t>(n));
      break;
    }
    default:
      break;
  }
  return out;
}

std::string SqlValue::type_name() const {
  switch (type) {
    case null: return "NULL";
    case integer: return "an integer";
    case real: return "a real";
    case text: return "text";
    case blob: return is_mesh_value(s) ? "a mesh" : is_named_arguments(s) ? "named arguments" : "a blob";
  }
  return "?";
}

std::string type_name(sqlite3_value* v) {
  switch (sqlite3_value_type(v)) {
    case SQLITE_INTEGER: return "an integer";
    case SQLITE_FLOAT: return "a real";
    case SQLITE_TEXT: return "text";
    case SQLITE_NULL: return "NULL";
    default: break;
  }
  // A blob: only its head is needed to tell a mesh or named arguments (no copy of a body).
  const auto n = static_cast<std::size_t>(sqlite3_value_bytes(v));
  const std::string_view head(static_cast<const char*>(sqlite3_value_blob(v)), std::min(n, kMeshHeaderBytes));
  if (is_named_arguments(head)) return "named arguments";
  return head.size() == kMeshHeaderBytes && is_mesh_value(head) ? "a mesh" : "a blob";
}

bool is_named_arguments(std::string_view bytes) { return bytes.size() >= 4 && std::memcmp(bytes.data(), kNamedMagic, 4) == 0; }

std::string encode_named_arguments(const std::vector<std::pair<std::string, SqlValue>>& args) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, v] : args) {
    switch (v.type) {
      case SqlValue::null: j[name] = nullptr; break;
      case SqlValue::integer: j[name] = v.i; break;
      case SqlValue::real: j[name] = v.r; break;
      case SqlValue::text: j[name] = v.s; break;
      case SqlValue::blob: throw_usage("the named argument '" + name + "' is " + v.type_name() + "; named arguments take numbers or text");
    }
  }
  return std::string(kNamedMagic, 4) + j.dump();
}

std::map<std::string, SqlValue> decode_named_arguments(std::string_view bytes) {
  if (!is_named_arguments(bytes)) throw_usage("not named arguments");
  std::map<std::string, SqlValue> out;
  const auto j = nlohmann::json::parse(bytes.substr(4));
  for (auto it = j.begin(); it != j.end(); ++it) {
    SqlValue v;
    if (it->is_number_integer()) v.type = SqlValue::integer, v.i = it->get<std::int64_t>();
    else if (it->is_number()) v.type = SqlValue::real, v.r = it->get<double>();
    else if (it->is_string()) v.type = SqlValue::text, v.s = it->get<std::string>();
    else if (it->is_boolean()) v.type = SqlValue::integer, v.i = it->get<bool>() ? 1 : 0;
    out[it.key()] = v;
  }
  return out;
}

Arguments split_arguments(std::vector<SqlValue> values) {
  Arguments a;
  if (!values.empty() && values.back().type == SqlValue::blob && is_named_arguments(values.back().s)) {
    a.named = decode_named_arguments(values.back().s);
    values.pop_back();
  }
  for (const auto& v : values)
    if (v.type == SqlValue::blob && is_named_arguments(v.s)) throw_usage("named arguments must come last");
  a.positional = std::move(values);
  return a;
}

double number_argument(const std::string& function, const Arguments& a, std::size_t index) {
  const SqlValue& v = a.positional.at(index);
  if (!v.is_number())
    throw_usage(function + "(): argument " + std::to_string(index + 1) + " must be a number, not " + v.type_name());
  return v.number();
}

std::string text_argument(const std::string& function, const Arguments& a, std::size_t index) {
  const SqlValue& v = a.positional.at(index);
  if (v.type != SqlValue::text) throw_usage(function + "(): argument " + std::to_string(index + 1) + " must be text, not " + v.type_name());
  return v.s;
}

double named_number(const std::string& function, const Arguments& a, const std::string& name, double fallback) {
  const auto it = a.named.find(name);
  if (it == a.named.end()) return fallback;
  if (!it->second.is_number()) throw_usage(function + "(): " + name + " must be a number, not " + it->second.type_name());
  return it->second.number();
}

void check_named(const std::string& function, const Arguments& a, const std::vector<std::string>& allowed) {
  for (const auto& [name, v] : a.named) {
    bool ok = false;
    for (const auto& n : allowed) ok = ok || n == name;
    if (!ok) {
      std::string list;
      for (const auto& n : allowed) list += (list.empty() ? "" : ", ") + n;
      throw_usage(function + "(): no argument named '" + name + "'" + (list.empty() ? " (it takes none)" : " (it takes " + list + ")"));
    }
  }
}

}  // namespace bodyspace::query
