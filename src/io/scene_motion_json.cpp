// Scene keys for placement, initial motion and colliders (see the header).
#include "io/scene_motion_json.hpp"

namespace csmfrac::scene_io {

namespace {

constexpr RealRange kAngleRange{-36000.0, 36000.0, false, false};  // degrees: a hundred turns either way
constexpr RealRange kUnitInterval{0.0, 1.0, false, false};
constexpr RealRange kSettleRange{0.0, 0.1, false, false};  // contact.settle (docs/scenes.md)
// Positions are single precision: a metre-sized object a million metres
// from the origin has centimetre roundings, and past that the mesh falls
// apart. Placements and colliders stay within this of the origin.
constexpr RealRange kWorldRange{-1e6, 1e6, false, false};

Vec3d nonZero(const SceneNode& node, const char* what) {
  const Vec3d v = node.vec3();
  if (!(norm(v) > 0.0)) node.fail("must not be zero (it is " + std::string(what) + ")");
  return v;
}

AxisAngle readRotate(const SceneNode& node) {
  node.expectObject({"axis", "degrees"});
  AxisAngle turn;
  turn.axis = nonZero(node.required("axis", "the rotation axis, [x, y, z]"), "the rotation axis");
  turn.axis = turn.axis / norm(turn.axis);
  turn.degrees = node.required("degrees", "the angle in degrees, right-handed about the axis").real(kAngleRange);
  return turn;
}

void readBox(const SceneNode& node, ColliderSpec& c) {
  const SceneNode min = node.required("min", "the box's smallest corner, [x, y, z]");
  const SceneNode max = node.required("max", "the box's largest corner, [x, y, z]");
  c.boxMin = min.vec3(kWorldRange);
  c.boxMax = max.vec3(kWorldRange);
  for (int axis = 0; axis < 3; ++axis)
    if (!(c.boxMin[axis] < c.boxMax[axis]))
      min.fail(min.json().dump() + " is not below max " + max.json().dump() + " in " + "xyz"[axis] +
               " (the box needs a size in every direction)");
  if (auto rotate = node.find("rotate")) c.rotate = readRotate(*rotate);
}

// The keys each shape takes, besides the ones every collider takes.
void rejectOthers(const SceneNode& node, ColliderSpec::Shape shape, const std::string& type) {
  const std::string why = "is not a key of a \"" + type + "\" collider";
  const bool plane = shape == ColliderSpec::Shape::Plane, box = shape == ColliderSpec::Shape::Box;
  const bool sphere = shape == ColliderSpec::Shape::Sphere;
  if (!plane)
    for (const char* key : {"point", "normal"}) node.rejectKey(key, why);
  if (!box)
    for (const char* key : {"min", "max", "rotate"}) node.rejectKey(key, why);
  if (!sphere)
    for (const char* key : {"center", "radius"}) node.rejectKey(key, why);
}

ColliderSpec readCollider(const SceneNode& node, std::size_t index) {
  node.expectObject({"name", "type", "point", "normal", "min", "max", "rotate", "center", "radius", "friction",
                     "restitution", "keyframes"});
  ColliderSpec c;
  c.name = "collider" + std::to_string(index);
  if (auto name = node.find("name")) c.name = name->nonEmptyString();
  const SceneNode type = node.required("type", "\"plane\", \"box\" or \"sphere\"");
  c.shape = type.choice<ColliderSpec::Shape>(
      {{"plane", ColliderSpec::Shape::Plane}, {"box", ColliderSpec::Shape::Box}, {"sphere", ColliderSpec::Shape::Sphere}});
  rejectOthers(node, c.shape, type.string());
  switch (c.shape) {
    case ColliderSpec::Shape::Plane:
      if (auto point = node.find("point")) c.point = point->vec3(kWorldRange);
      if (auto normal = node.find("normal")) c.normal = nonZero(*normal, "the plane's normal");
      c.normal = c.normal / norm(c.normal);
      break;
    case ColliderSpec::Shape::Box: readBox(node, c); break;
    case ColliderSpec::Shape::Sphere:
      c.center = node.required("center", "the sphere's centre, [x, y, z]").vec3(kWorldRange);
      c.radius = node.required("radius", "the sphere's radius in metres").real({0.0, 1e6, true, false});
      break;
  }
  if (auto v = node.find("friction")) c.friction = v->real(kNonNegative);
  if (auto v = node.find("restitution")) c.restitution = v->real(kUnitInterval);
  if (auto keys = node.find("keyframes")) c.keyframes = readKeyframes(*keys, false);
  return c;
}

// ---- handles -------------------------------------------------------------------

Selection readSelection(const SceneNode& node) {
  node.expectObject({"box", "sphere", "ids"});
  if (node.json().size() != 1) {
    node.fail("needs exactly one of \"box\", \"sphere\" or \"ids\", got " + std::to_string(node.json().size()));
  }
  Selection select;
  if (auto box = node.find("box")) {
    box->expectObject({"min", "max"});
    select.kind = Selection::Kind::Box;
    const SceneNode min = box->required("min");
    const SceneNode max = box->required("max");
    select.boxMin = min.vec3();
    select.boxMax = max.vec3();
    for (int axis = 0; axis < 3; ++axis) {
      if (select.boxMin[axis] > select.boxMax[axis]) {
        min.fail(min.json().dump() + " exceeds max " + max.json().dump() + " in " + "xyz"[axis] +
                 " (min must be <= max in every component)");
      }
    }
  } else if (auto sphere = node.find("sphere")) {
    sphere->expectObject({"center", "radius"});
    select.kind = Selection::Kind::Sphere;
    select.center = sphere->required("center").vec3();
    select.radius = sphere->required("radius").real(kPositive);
  } else {
    const SceneNode ids = node.required("ids");
    select.kind = Selection::Kind::Ids;
    for (const SceneNode& id : ids.elements()) select.ids.push_back(id.index());
    if (select.ids.empty()) ids.fail("must list at least one vertex id");
  }
  return select;
}

HandleSpec readHandle(const SceneNode& node, std::size_t index) {
  node.expectObject({"name", "type", "select", "keyframes", "axis", "pivot", "force", "start", "end"});
  HandleSpec handle;
  handle.name = "handle" + std::to_string(index);
  if (auto name = node.find("name")) handle.name = name->nonEmptyString();
  const SceneNode type = node.required("type", "\"fixed\", \"scripted\" or \"force\"");
  handle.type = type.choice<HandleSpec::Type>({{"fixed", HandleSpec::Type::Fixed},
                                               {"scripted", HandleSpec::Type::Scripted},
                                               {"force", HandleSpec::Type::Force}});
  const std::string thisOne = " (this one is \"" + type.string() + "\")";
  handle.select = readSelection(node.required("select", "\"box\", \"sphere\" or \"ids\""));

  if (handle.type == HandleSpec::Type::Scripted) {
    handle.keyframes = readKeyframes(node.required("keyframes", "a scripted handle needs keyframes"), true);
    if (auto axis = node.find("axis")) {
      const Vec3d a = axis->vec3();
      if (!(norm(a) > 0.0)) axis->fail("must not be zero (it is the rotation axis)");
      handle.axis = a / norm(a);
    }
    if (auto pivot = node.find("pivot")) handle.pivot = pivot->vec3();
  } else {
    for (const char* key : {"keyframes", "axis", "pivot"})
      node.rejectKey(key, "only allowed for \"scripted\" handles" + thisOne);
  }
  if (handle.type == HandleSpec::Type::Force) {
    handle.force = node.required("force", "the total force in newtons, [x, y, z]").vec3();
    if (auto start = node.find("start")) handle.startSeconds = start->real(kNonNegative);
    if (auto end = node.find("end")) {
      handle.endSeconds = end->real();
      if (handle.endSeconds <= handle.startSeconds) {
        end->fail(end->json().dump() + " must be greater than start (" + formatNumber(handle.startSeconds) + ")");
      }
    }
  } else {
    for (const char* key : {"force", "start", "end"}) {
      node.rejectKey(key, "only allowed for \"force\" handles" + thisOne);
    }
  }
  return handle;
}

}  // namespace

std::vector<Keyframe> readKeyframes(const SceneNode& node, bool angles) {
  std::vector<Keyframe> keyframes;
  for (const SceneNode& element : node.elements()) {
    // Colliders move along offsets only (a turned box keeps its "rotate").
    if (angles)
      element.expectObject({"t", "offset", "angle"});
    else
      element.expectObject({"t", "offset"});
    Keyframe key;
    const SceneNode t = element.required("t");
    key.timeSeconds = t.real(kNonNegative);
    key.offset = element.required("offset").vec3();
    if (auto angle = element.find("angle")) key.angleDegrees = angle->real(kAngleRange);
    if (!keyframes.empty() && key.timeSeconds <= keyframes.back().timeSeconds) {
      t.fail(t.json().dump() + " must be greater than the previous keyframe's t (" +
             formatNumber(keyframes.back().timeSeconds) + ")");
    }
    keyframes.push_back(key);
  }
  if (keyframes.empty()) node.fail("must list at least one keyframe");
  return keyframes;
}

Placement readPlacement(const SceneNode& node) {
  node.expectObject({"translate", "rotate", "scale"});
  Placement placement;
  if (auto v = node.find("scale")) placement.scale = v->real({1e-6, 1e6, false, false});
  if (auto v = node.find("translate")) placement.translate = v->vec3(kWorldRange);
  if (auto v = node.find("rotate")) placement.rotate = readRotate(*v);
  return placement;
}

ContactSettings readContact(const SceneNode& node) {
  node.expectObject({"enabled", "thickness", "friction", "settle"});
  ContactSettings contact;
  if (auto v = node.find("enabled")) contact.enabled = v->boolean();
  if (auto v = node.find("thickness")) contact.thickness = v->realOrZero(kPositive);
  if (auto v = node.find("friction")) contact.friction = v->real(kNonNegative);
  if (auto v = node.find("settle")) contact.settle = v->real(kSettleRange);
  return contact;
}

InitialMotion readInitialMotion(const SceneNode& node) {
  node.expectObject({"velocity", "angular_velocity"});
  InitialMotion motion;
  if (auto v = node.find("velocity")) motion.velocity = v->vec3();
  if (auto v = node.find("angular_velocity")) motion.angularVelocity = v->vec3();
  return motion;
}

std::vector<ColliderSpec> readColliders(const SceneNode& node) {
  std::vector<ColliderSpec> colliders;
  const std::vector<SceneNode> elements = node.elements();
  for (std::size_t i = 0; i < elements.size(); ++i) {
    ColliderSpec c = readCollider(elements[i], i);
    for (std::size_t j = 0; j < colliders.size(); ++j)
      if (colliders[j].name == c.name)
        elements[i].failAt("name", "\"" + c.name + "\" is already the name of " + node.childPath(std::to_string(j)));
    colliders.push_back(std::move(c));
  }
  return colliders;
}

std::vector<HandleSpec> readHandles(const SceneNode& node, const std::string& defaultPrefix) {
  std::vector<HandleSpec> handles;
  const std::vector<SceneNode> elements = node.elements();
  for (std::size_t i = 0; i < elements.size(); ++i) {
    HandleSpec handle = readHandle(elements[i], i);
    if (!elements[i].has("name")) handle.name = defaultPrefix + handle.name;
    for (std::size_t j = 0; j < handles.size(); ++j) {
      if (handles[j].name == handle.name) {
        elements[i].failAt("name", "\"" + handle.name + "\" is already the name of " +
                                       node.childPath(std::to_string(j)));
      }
    }
    handles.push_back(std::move(handle));
  }
  return handles;
}


}  // namespace csmfrac::scene_io
