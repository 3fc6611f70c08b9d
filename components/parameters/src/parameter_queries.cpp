#include "parameter_queries.hpp"

#include "cdik/parameters/wire_conversion.hpp"

namespace cdik::parameters::detail {

ListParametersService::Response answerList(const ParameterStore& store, const ListParametersService::Request& request) {
  const ListResult listed = store.list(request.prefixes(), request.depth());
  ListParametersService::Response response;
  response.result().names(listed.names);
  response.result().prefixes(listed.prefixes);
  return response;
}

GetParametersService::Response answerGet(const ParameterStore& store, const GetParametersService::Request& request) {
  GetParametersService::Response response;
  for (const std::string& name : request.names()) {
    const ParameterValue* value = store.value(name);
    response.values().push_back(toWire(value ? *value : ParameterValue{}));
  }
  return response;
}

DescribeParametersService::Response answerDescribe(const ParameterStore& store,
                                                   const DescribeParametersService::Request& request) {
  DescribeParametersService::Response response;
  for (const std::string& name : request.names()) {
    const ParameterDeclaration* declaration = store.find(name);
    if (declaration) {
      response.descriptors().push_back(toDescriptor(*declaration));
    } else {
      rcl_interfaces::msg::dds_::ParameterDescriptor_ unknown;
      unknown.name(name);
      response.descriptors().push_back(unknown);
    }
  }
  return response;
}

GetParameterTypesService::Response answerGetTypes(const ParameterStore& store,
                                                  const GetParameterTypesService::Request& request) {
  GetParameterTypesService::Response response;
  for (const std::string& name : request.names()) {
    const ParameterDeclaration* declaration = store.find(name);
    response.types().push_back(static_cast<uint8_t>(declaration ? declaration->type : ParameterType::kNotSet));
  }
  return response;
}

DecodedParameter decodeParameter(const rcl_interfaces::msg::dds_::Parameter_& wire) {
  DecodedParameter decoded;
  decoded.parameter.name = wire.name();
  const std::optional<ParameterValue> value = fromWire(wire.value());
  if (value) {
    decoded.parameter.value = *value;
  } else {
    decoded.problem = "parameter '" + wire.name() + "' has type code " +
                      std::to_string(static_cast<unsigned>(wire.value().type())) +
                      ", which is no rcl_interfaces/msg/ParameterType";
  }
  return decoded;
}

}  // namespace cdik::parameters::detail
