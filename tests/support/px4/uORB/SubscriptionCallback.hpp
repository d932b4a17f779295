// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md).
#pragma once
#include <px4_platform_common/px4_work_queue/WorkItem.hpp>
#include "Subscription.hpp"

namespace uORB {
class SubscriptionCallbackWorkItem : public Subscription {
public:
	SubscriptionCallbackWorkItem(px4::WorkItem *item, Topic *topic) : Subscription(topic) { (void)item; }
	bool registerCallback() { return true; }
	void unregisterCallback() {}
};
} // namespace uORB
