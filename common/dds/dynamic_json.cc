#include "common/dds/dynamic_json.h"

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace lcerl::dds {
namespace types = eprosima::fastrtps::types;

namespace {

// %.<digits>g; integers (and the exact forms) with digits = 17.
std::string Number(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "\"NaN\"" : (v > 0 ? "\"Infinity\"" : "\"-Infinity\"");
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

// The digits of a floating-point value: enough to read it back exactly, or the options' rounding.
int FloatDigits(const JsonOptions& o, bool is_float) {
  return o.significant_digits > 0 ? o.significant_digits : (is_float ? 9 : 17);
}

bool IsNumericKind(types::TypeKind k) {
  switch (k) {
    case types::TK_BYTE: case types::TK_INT16: case types::TK_INT32: case types::TK_INT64:
    case types::TK_UINT16: case types::TK_UINT32: case types::TK_UINT64:
    case types::TK_FLOAT32: case types::TK_FLOAT64:
      return true;
    default:
      return false;
  }
}

// Reads a numeric member (or sequence element) as double; integers up to 2^53 are exact.
double ReadNumber(types::DynamicData* d, types::TypeKind k, types::MemberId id) {
  switch (k) {
    case types::TK_BYTE: { types::octet v = 0; d->get_byte_value(v, id); return v; }
    case types::TK_INT16: { int16_t v = 0; d->get_int16_value(v, id); return v; }
    case types::TK_INT32: { int32_t v = 0; d->get_int32_value(v, id); return v; }
    case types::TK_INT64: { int64_t v = 0; d->get_int64_value(v, id); return static_cast<double>(v); }
    case types::TK_UINT16: { uint16_t v = 0; d->get_uint16_value(v, id); return v; }
    case types::TK_UINT32: { uint32_t v = 0; d->get_uint32_value(v, id); return v; }
    case types::TK_UINT64: { uint64_t v = 0; d->get_uint64_value(v, id); return static_cast<double>(v); }
    case types::TK_FLOAT32: { float v = 0; d->get_float32_value(v, id); return v; }
    case types::TK_FLOAT64: { double v = 0; d->get_float64_value(v, id); return v; }
    default: return 0;
  }
}

std::string ScalarJson(types::DynamicData* d, types::TypeKind k, types::MemberId id, const JsonOptions& o) {
  switch (k) {
    case types::TK_INT64: { int64_t v = 0; d->get_int64_value(v, id); return std::to_string(v); }
    case types::TK_UINT64: { uint64_t v = 0; d->get_uint64_value(v, id); return std::to_string(v); }
    case types::TK_BOOLEAN: { bool v = false; d->get_bool_value(v, id); return v ? "true" : "false"; }
    case types::TK_CHAR8: { char v = 0; d->get_char8_value(v, id); return JsonQuote(std::string(1, v)); }
    case types::TK_STRING8: { std::string v; d->get_string_value(v, id); return JsonQuote(v); }
    case types::TK_ENUM: { std::string v; d->get_enum_value(v, id); return JsonQuote(v); }
    case types::TK_FLOAT32: return Number(ReadNumber(d, k, id), FloatDigits(o, true));
    case types::TK_FLOAT64: return Number(ReadNumber(d, k, id), FloatDigits(o, false));
    default:
      if (IsNumericKind(k)) return Number(ReadNumber(d, k, id), 17);
      return "null";
  }
}

types::DynamicType_ptr Resolve(types::DynamicType_ptr t) {
  while (t && t->get_kind() == types::TK_ALIAS) t = t->get_type_descriptor()->get_base_type();
  return t;
}

void Write(types::DynamicData* d, types::DynamicType_ptr type, const JsonOptions& o, std::string& out);

void WriteSequence(types::DynamicData* d, types::DynamicType_ptr type, const JsonOptions& o, std::string& out) {
  types::DynamicType_ptr elem = Resolve(type->get_type_descriptor()->get_element_type());
  const uint32_t n = d->get_item_count();
  const types::TypeKind k = elem->get_kind();
  const bool summarize = !o.full && n > o.max_full_elements;
  if (summarize && IsNumericKind(k)) {
    double lo = INFINITY, hi = -INFINITY, sum = 0;
    for (uint32_t i = 0; i < n; ++i) {
      double v = ReadNumber(d, k, i);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
    }
    const bool is_float = k == types::TK_FLOAT32;
    const int digits = k == types::TK_FLOAT32 || k == types::TK_FLOAT64 ? FloatDigits(o, is_float) : 17;
    out += "{\"len\":" + std::to_string(n) + ",\"min\":" + Number(lo, digits) + ",\"max\":" + Number(hi, digits) +
           ",\"mean\":" + Number(sum / n, FloatDigits(o, false)) + "}";
    return;
  }
  if (summarize && k == types::TK_BOOLEAN) {
    uint32_t trues = 0;
    for (uint32_t i = 0; i < n; ++i) {
      bool v = false;
      d->get_bool_value(v, i);
      trues += v;
    }
    out += "{\"len\":" + std::to_string(n) + ",\"true\":" + std::to_string(trues) + "}";
    return;
  }
  out += '[';
  for (uint32_t i = 0; i < n; ++i) {
    if (i) out += ',';
    if (k == types::TK_STRUCTURE || k == types::TK_SEQUENCE) {
      types::DynamicData* child = d->loan_value(i);
      Write(child, elem, o, out);
      d->return_loaned_value(child);
    } else {
      out += ScalarJson(d, k, i, o);
    }
  }
  out += ']';
}

void WriteStruct(types::DynamicData* d, types::DynamicType_ptr type, const JsonOptions& o, std::string& out) {
  std::map<types::MemberId, types::DynamicTypeMember*> members;
  type->get_all_members(members);
  out += '{';
  bool first = true;
  for (const auto& [id, member] : members) {
    if (!first) out += ',';
    first = false;
    const types::MemberDescriptor* desc = member->get_descriptor();
    types::DynamicType_ptr mtype = Resolve(desc->get_type());
    out += JsonQuote(desc->get_name()) + ':';
    const types::TypeKind k = mtype->get_kind();
    if (k == types::TK_STRUCTURE || k == types::TK_SEQUENCE) {
      types::DynamicData* child = d->loan_value(id);
      if (child == nullptr) {
        out += "null";
        continue;
      }
      Write(child, mtype, o, out);
      d->return_loaned_value(child);
    } else {
      out += ScalarJson(d, k, id, o);
    }
  }
  out += '}';
}

void Write(types::DynamicData* d, types::DynamicType_ptr type, const JsonOptions& o, std::string& out) {
  type = Resolve(type);
  switch (type->get_kind()) {
    case types::TK_STRUCTURE: WriteStruct(d, type, o, out); break;
    case types::TK_SEQUENCE: WriteSequence(d, type, o, out); break;
    default: out += "null"; break;
  }
}

}  // namespace

std::string JsonQuote(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string DynamicToJson(types::DynamicData* data, const types::DynamicType_ptr& type, const JsonOptions& options) {
  std::string out;
  Write(data, type, options, out);
  return out;
}

}  // namespace lcerl::dds
