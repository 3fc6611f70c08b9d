#pragma once
// One DDS domain id per multi-process test, so that `ctest -j` runs them side by side without cross-talk.
// cdik_parameters' tests use 160-189 (the Python peer test takes 189); keep other components' tests out
// of this range.

namespace cdik::parameters::testing {

enum TestDomain : int {
  kDomainCliList = 160,
  kDomainCliGetSetDescribe = 161,
  kDomainCliRejections = 162,
  kDomainCliDump = 163,
  kDomainCliNoServer = 164,  // nothing runs here on purpose
  kDomainCliSetAtomic = 165,
  kDomainRejections = 166,
  kDomainRejectionHook = 167,
  kDomainAtomic = 168,
  kDomainAtomicRefusedByNode = 169,
  kDomainCorrelation = 170,
  kDomainParameterEvents = 171,
  kDomainParameterTopic = 172,
  kDomainDiscoveryInfo = 173,
  kDomainCliDescribeAll = 174,
  kDomainPythonPeer = 189,
};

}  // namespace cdik::parameters::testing
