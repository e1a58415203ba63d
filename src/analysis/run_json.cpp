#include "analysis/run_json.h"

#include <cmath>
#include <fstream>

#include "common/error.h"

namespace frdp::analysis {

void JsonField::Fail(const std::string& what) const {
  throw UserError(Str(file_, ": ", path_.empty() ? "the top level" : path_, " ", what));
}

bool JsonField::contains(const std::string& key) const {
  return j_->is_object() && j_->contains(key);
}

JsonField JsonField::at(const std::string& key) const {
  if (!j_->is_object()) Fail("must be an object");
  const auto it = j_->find(key);
  const std::string path = path_.empty() ? key : path_ + "." + key;
  if (it == j_->end()) throw UserError(Str(file_, ": missing key '", path, "'"));
  return JsonField(*it, file_, path);
}

JsonField JsonField::at(size_t i) const {
  if (i >= size()) Fail(Str("has no element ", i));
  return JsonField((*j_)[i], file_, Str(path_, "[", i, "]"));
}

size_t JsonField::size() const {
  if (!j_->is_array()) Fail("must be an array");
  return j_->size();
}

double JsonField::number() const {
  if (!j_->is_number()) Fail(Str("must be a number, got ", j_->dump()));
  const double v = j_->get<double>();
  if (!std::isfinite(v)) Fail(Str("must be finite, got ", j_->dump()));
  return v;
}

std::int64_t JsonField::integer(std::int64_t lo, std::int64_t hi) const {
  const std::string range = Str("an integer in [", lo, ", ", hi, "], got ", j_->dump());
  if (j_->is_number_integer()) {
    if (j_->is_number_unsigned() && j_->get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
      Fail("must be " + range);
    const std::int64_t v = j_->get<std::int64_t>();
    if (v < lo || v > hi) Fail("must be " + range);
    return v;
  }
  Fail("must be " + range);
}

std::string JsonField::string() const {
  if (!j_->is_string()) Fail(Str("must be a string, got ", j_->dump()));
  return j_->get<std::string>();
}

bool JsonField::boolean() const {
  if (!j_->is_boolean()) Fail(Str("must be true or false, got ", j_->dump()));
  return j_->get<bool>();
}

nlohmann::json ReadJsonFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  FRDP_THROW_UNLESS(in.good(), Str(file.string(), ": cannot be read"));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str(file.string(), ": malformed JSON: ", e.what()));
  }
}

}  // namespace frdp::analysis
