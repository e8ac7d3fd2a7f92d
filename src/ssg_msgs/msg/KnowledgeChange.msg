# One change of the task layer's knowledge base (knowledge_base_node, topic knowledge/changes).
std_msgs/Header header
uint64 version                  # the knowledge base's version after the change
string op                       # "add" or "remove"
string kind                     # "instance", "fact", "function" or "goal"
string item                     # "(in soup_can bag)", "soup_can - item", "(= (pick_time a l) 8.5)"
