// libFuzzer target of the parameter requests (components/parameters) on what a client can send. Input: a selector
// byte (fuzz_inputs.hpp: set_parameters or set_parameters_atomically, rmw_fastrtps or rmw_cyclonedds layout),
// then the request payload as the service reader receives it. It takes the server's path: decodeCdr (the
// generated type over fastcdr, after the 16-byte Cyclone header in that layout), decodeParameter, the table's
// checkBatch, the node's apply (applyToControllerConfig), commit; set_parameters one parameter at a time,
// set_parameters_atomically all or nothing. The table is the node's: the controller tunables and the read-only
// robots and topics. Asserts: no crash or undefined behaviour; a refusal names a parameter and a reason and
// changes no value; after every request each value has its declared type and lies in its declared range, the
// controller config validates, and the table and the config agree.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdik/parameters/controller_parameters.hpp"
#include "cdik/parameters/parameter_store.hpp"
#include "cdik/ros_dds/raw_payload.hpp"
#include "fuzz_inputs.hpp"
#include "parameter_queries.hpp"
#include "parameter_services.hpp"

namespace {

namespace params = cdik::parameters;
using params::detail::SetParametersAtomicallyService;
using params::detail::SetParametersService;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "parameter finding: %s\n", what.c_str());
  std::abort();
}

/// The node's table (node_parameters.cpp): the controller tunables, then its read-only values.
const params::ParameterStore& initialStore() {
  static const params::ParameterStore store = [] {
    std::vector<params::ParameterDeclaration> declarations = params::controllerParameterDeclarations();
    declarations.push_back(params::readOnlyParameter("robots", std::vector<std::string>{"left", "right"}, "chains"));
    declarations.push_back(
        params::readOnlyParameter("topics", std::vector<std::string>{"/left/target_pose", "/cdik/status"}, "topics"));
    return params::ParameterStore(std::move(declarations),
                                  params::controllerParameterValues(cdik::core::ControllerConfig{}));
  }();
  return store;
}

bool inRange(const params::ParameterDeclaration& declaration, const params::ParameterValue& value) {
  if (!declaration.range) return true;
  const params::NumericRange& range = *declaration.range;
  if (const auto* real = std::get_if<double>(&value)) return range.contains(*real);
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return range.contains(static_cast<double>(*integer));
  if (const auto* reals = std::get_if<std::vector<double>>(&value)) {
    for (double element : *reals) {
      if (!range.contains(element)) return false;
    }
  }
  if (const auto* integers = std::get_if<std::vector<std::int64_t>>(&value)) {
    for (std::int64_t element : *integers) {
      if (!range.contains(static_cast<double>(element))) return false;
    }
  }
  return true;
}

/// One batch the way ParameterServer::setBatch takes it, with the node's apply callback.
void setBatch(params::ParameterStore& store, cdik::core::ControllerConfig& config,
              const std::vector<params::NamedValue>& batch) {
  const std::vector<params::NamedValue> before = store.values();
  params::BatchResult result = store.checkBatch(batch);
  if (result.successful) {
    const params::SetOutcome outcome = params::applyToControllerConfig(config, batch);
    if (outcome.successful) {
      store.commit(batch);
      return;
    }
    if (outcome.reason.empty()) finding("the apply step refused without a reason");
    result = params::refusedByOwner(batch, outcome);
  }
  if (result.successful || result.reason.empty() || result.rejections.empty()) {
    finding("a refusal without a reason or a rejected parameter");
  }
  const std::vector<params::NamedValue> after = store.values();
  for (std::size_t i = 0; i < after.size(); ++i) {
    if (!(after[i].value == before[i].value)) finding("a refused batch changed " + after[i].name);
  }
}

void checkInvariants(const params::ParameterStore& store, const cdik::core::ControllerConfig& config) {
  for (const params::ParameterDeclaration& declaration : store.declarations()) {
    const params::ParameterValue* value = store.value(declaration.name);
    if (value == nullptr) finding("no value for " + declaration.name);
    if (params::typeOf(*value) != declaration.type) finding(declaration.name + " changed its type");
    if (!inRange(declaration, *value))
      finding(declaration.name + " = " + params::formatValue(*value) + " out of range");
  }
  try {
    config.validate();
  } catch (const std::invalid_argument& error) {
    finding(std::string("the applied controller config does not validate: ") + error.what());
  }
  for (const auto& [name, value] : params::controllerParameterValues(config)) {
    const params::ParameterValue* stored = store.value(name);
    if (stored == nullptr || !(*stored == value)) finding("the table and the controller config differ on " + name);
  }
}

template <typename Request>
bool decode(const std::uint8_t* bytes, std::size_t size, bool cyclone, Request& request) {
  cdik::ros_dds::RawPayload raw;
  raw.bytes.assign(bytes, bytes + size);
  cdik::ros_dds::CycloneRequestHeader header;
  return cdik::ros_dds::decodeCdr(raw, request, cyclone ? &header : nullptr);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool cyclone = (data[0] & cdik::fuzz::kParameterCyclone) != 0;
  const bool atomically = (data[0] & cdik::fuzz::kParameterAtomically) != 0;
  params::ParameterStore store = initialStore();
  cdik::core::ControllerConfig config;

  if (atomically) {
    SetParametersAtomicallyService::Request request;
    if (!decode(data + 1, size - 1, cyclone, request)) return 0;
    std::vector<params::NamedValue> batch;
    bool undecodable = false;
    for (const auto& wire : request.parameters()) {
      const params::detail::DecodedParameter decoded = params::detail::decodeParameter(wire);
      if (!decoded.problem.empty()) undecodable = true;
      batch.push_back(decoded.parameter);
    }
    // The server refuses the whole request on an undecodable element, before the table sees it.
    if (!undecodable) setBatch(store, config, batch);
  } else {
    SetParametersService::Request request;
    if (!decode(data + 1, size - 1, cyclone, request)) return 0;
    for (const auto& wire : request.parameters()) {
      const params::detail::DecodedParameter decoded = params::detail::decodeParameter(wire);
      if (decoded.problem.empty()) setBatch(store, config, {decoded.parameter});
    }
  }
  checkInvariants(store, config);
  return 0;
}
