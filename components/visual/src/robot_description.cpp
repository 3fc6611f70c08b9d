#include "cdik/visual/robot_description.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cstdio>
#include <set>
#include <stdexcept>

#include "cdik/core/resource_path.hpp"
#include "cdik/visual/scene_frames.hpp"

namespace cdik::visual {

namespace {

namespace xml = tinyxml2;

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

/// URDF's origin attributes of X: xyz and fixed-axis roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)).
void setOrigin(xml::XMLElement* origin, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation();
  const Eigen::Vector3d ypr = X.linear().eulerAngles(2, 1, 0);
  origin->SetAttribute("xyz", (number(p.x()) + " " + number(p.y()) + " " + number(p.z())).c_str());
  origin->SetAttribute("rpy", (number(ypr[2]) + " " + number(ypr[1]) + " " + number(ypr[0])).c_str());
}

const core::ChainSpec& specOf(const core::SceneFile& scene, const std::string& chain) {
  for (const core::ChainSpec& spec : scene.spec.chains) {
    if (spec.name == chain) return spec;
  }
  throw std::runtime_error("robot description: the scene has no chain '" + chain + "'");
}

/// The links the core moves: from the base through fixed joints and the chain's actuated joints.
std::set<std::string> keptLinks(const core::ChainModel& chain, const urdf::ModelInterface& urdf) {
  std::set<std::string> joints;
  for (const core::JointModel& joint : chain.joints) joints.insert(joint.name);
  std::set<std::string> kept{chain.link_names.front()};
  std::vector<urdf::LinkConstSharedPtr> pending{urdf.getLink(chain.link_names.front())};
  while (!pending.empty()) {
    const urdf::LinkConstSharedPtr link = pending.back();
    pending.pop_back();
    if (!link) continue;
    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      if (joint->type != urdf::Joint::FIXED && joints.count(joint->name) == 0) continue;
      kept.insert(joint->child_link_name);
      pending.push_back(urdf.getLink(joint->child_link_name));
    }
  }
  return kept;
}

void renameAttribute(xml::XMLElement* element, const char* attribute, const std::string& prefix) {
  if (element == nullptr) return;
  const char* value = element->Attribute(attribute);
  if (value != nullptr) element->SetAttribute(attribute, (prefix + value).c_str());
}

/// Every <mesh filename> under `element` as a file:// URI of the file it names.
void resolveMeshes(xml::XMLElement* element, const std::string& base_dir, const std::string& where) {
  for (xml::XMLElement* child = element->FirstChildElement(); child != nullptr; child = child->NextSiblingElement()) {
    if (std::string(child->Name()) == "mesh" && child->Attribute("filename") != nullptr) {
      try {
        const std::string path = core::resolveResourceUri(child->Attribute("filename"), base_dir);
        child->SetAttribute("filename", ("file://" + path).c_str());
      } catch (const std::runtime_error& error) {
        throw std::runtime_error("robot description: " + where + ": " + error.what());
      }
    }
    resolveMeshes(child, base_dir, where);
  }
}

}  // namespace

std::string sceneRobotDescription(const core::SceneFile& scene, const core::SceneModel& model) {
  xml::XMLDocument out;
  out.InsertEndChild(out.NewDeclaration());
  xml::XMLElement* robot = out.NewElement("robot");
  robot->SetAttribute("name", "cdik_scene");
  out.InsertEndChild(robot);
  xml::XMLElement* root = out.NewElement("link");
  root->SetAttribute("name", scene.scene_frame.c_str());
  robot->InsertEndChild(root);

  for (const core::ChainModel& chain : model.chains) {
    const core::ChainSpec& spec = specOf(scene, chain.name);
    const std::string where = "chain '" + chain.name + "'";
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(spec.urdf_xml);
    if (!urdf) throw std::runtime_error("robot description: " + where + ": the URDF does not parse");
    const std::set<std::string> kept = keptLinks(chain, *urdf);
    xml::XMLDocument in;
    if (in.Parse(spec.urdf_xml.c_str()) != xml::XML_SUCCESS || in.RootElement() == nullptr) {
      throw std::runtime_error("robot description: " + where + ": " + in.ErrorStr());
    }
    const std::string prefix = chain.name + "/";
    // Materials are global in a URDF: prefixed, so that two chains' materials of one name do not clash.
    std::set<std::string> materials;
    for (xml::XMLElement* element = in.RootElement()->FirstChildElement("material"); element != nullptr;
         element = element->NextSiblingElement("material")) {
      if (element->Attribute("name") != nullptr) materials.insert(element->Attribute("name"));
      xml::XMLElement* copy = element->DeepClone(&out)->ToElement();
      renameAttribute(copy, "name", prefix);
      robot->InsertEndChild(copy);
    }
    for (xml::XMLElement* element = in.RootElement()->FirstChildElement(); element != nullptr;
         element = element->NextSiblingElement()) {
      const std::string tag = element->Name();
      if (tag == "link" && element->Attribute("name") != nullptr && kept.count(element->Attribute("name")) != 0) {
        xml::XMLElement* copy = element->DeepClone(&out)->ToElement();
        renameAttribute(copy, "name", prefix);
        for (xml::XMLElement* visual = copy->FirstChildElement("visual"); visual != nullptr;
             visual = visual->NextSiblingElement("visual")) {
          xml::XMLElement* material = visual->FirstChildElement("material");
          if (material != nullptr && material->Attribute("name") != nullptr &&
              materials.count(material->Attribute("name")) != 0) {
            renameAttribute(material, "name", prefix);
          }
        }
        resolveMeshes(copy, spec.urdf_base_dir, where + " link '" + element->Attribute("name") + "'");
        robot->InsertEndChild(copy);
      } else if (tag == "joint") {
        const xml::XMLElement* child = element->FirstChildElement("child");
        if (child == nullptr || child->Attribute("link") == nullptr || kept.count(child->Attribute("link")) == 0) {
          continue;
        }
        xml::XMLElement* copy = element->DeepClone(&out)->ToElement();
        renameAttribute(copy, "name", prefix);
        renameAttribute(copy->FirstChildElement("parent"), "link", prefix);
        renameAttribute(copy->FirstChildElement("child"), "link", prefix);
        renameAttribute(copy->FirstChildElement("mimic"), "joint", prefix);
        robot->InsertEndChild(copy);
      }
    }
    // The chain's base in the scene.
    xml::XMLElement* mount = out.NewElement("joint");
    mount->SetAttribute("name", (prefix + "mount").c_str());
    mount->SetAttribute("type", "fixed");
    xml::XMLElement* parent = out.NewElement("parent");
    parent->SetAttribute("link", scene.scene_frame.c_str());
    xml::XMLElement* child = out.NewElement("child");
    child->SetAttribute("link", chainFrameName(chain.name, chain.link_names.front()).c_str());
    xml::XMLElement* origin = out.NewElement("origin");
    setOrigin(origin, chain.X_SB);
    mount->InsertEndChild(origin);
    mount->InsertEndChild(parent);
    mount->InsertEndChild(child);
    robot->InsertEndChild(mount);
  }
  xml::XMLPrinter printer;
  out.Print(&printer);
  return printer.CStr();
}

}  // namespace cdik::visual
