// keyfit's contacts file: the ground contacts a reduction found (docs/contacts.md).
#include "contacts_json.h"

#include "builtin_formats.h"

namespace keyfit::contacts_json {

using Json = nlohmann::ordered_json;

Json spans_by_joint(const Skeleton& skeleton, const std::vector<ContactSpan>& spans,
                    double frame_time) {
  Json joints = Json::object();
  for (const ContactSpan& span : spans) {
    const std::string& name = skeleton.joints[static_cast<std::size_t>(span.joint)].name;
    if (!joints.contains(name)) joints[name] = Json::array();
    if (frame_time > 0) {
      joints[name].push_back({{"frames", {span.first, span.last}},
                              {"seconds", {span.first * frame_time, span.last * frame_time}}});
    } else {
      joints[name].push_back({span.first, span.last});
    }
  }
  return joints;
}

std::string format(const Reduction& reduction) {
  const ContactFigures& contacts = *reduction.contacts;
  const Clip& target = reduction.target;
  const Json document = {
      {"format", "keyfit.contacts"},
      {"version", 1},
      {"source", reduction.keyed.source},
      {"frames", target.frame_count},
      {"frame_time", target.frame_time},
      {"up_axis", std::string(1, "xyz"[contacts.up_axis])},
      {"joints", spans_by_joint(target.skeleton, contacts.spans, target.frame_time)}};
  return document.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

FormatDescriptor descriptor() {
  FormatDescriptor contacts;
  contacts.name = "keyfit contacts";
  contacts.extensions = {".contacts.json"};
  contacts.writes.contacts = true;
  contacts.write_contacts = single_file_writer<Reduction>(
      [](const Reduction& reduction) -> Result<std::string> { return format(reduction); });
  return contacts;
}

}  // namespace keyfit::contacts_json
