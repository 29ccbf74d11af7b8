// The descriptors of keyfit's own formats, each defined in its format's file and registered
// by register_builtin_formats.
#pragma once

#include "keyfit/io/format_registry.h"

namespace keyfit {

namespace bvh {
FormatDescriptor descriptor();  // BVH: reads clips, writes dense clips
}  // namespace bvh

namespace keys_json {
FormatDescriptor descriptor();  // keyfit's key file (.json): writes keys
}  // namespace keys_json

namespace maya_anim {
FormatDescriptor descriptor();  // Maya .anim: writes keys and dense clips
}  // namespace maya_anim

namespace csv {
FormatDescriptor descriptor();  // CSV: writes dense clips
}  // namespace csv

namespace c3d {
FormatDescriptor descriptor();  // C3D: reads and writes marker clips
}  // namespace c3d

namespace gltf {
FormatDescriptor
descriptor();  // glTF 2.0 (.gltf + .bin, .glb): reads clips, writes clips and quaternion keys
}  // namespace gltf

namespace asf_amc {
FormatDescriptor asf_descriptor();  // ASF: reads skeletons
FormatDescriptor amc_descriptor();  // AMC: reads clips, given their ASF and a frame rate
}  // namespace asf_amc

namespace contacts_json {
FormatDescriptor descriptor();  // keyfit's contacts file (.contacts.json): writes contacts
}  // namespace contacts_json

}  // namespace keyfit
