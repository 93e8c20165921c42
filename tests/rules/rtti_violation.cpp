// Deliberately breaks the engine rules (built with RTTI on): the check must refuse it.
struct Base {
  virtual ~Base();
};
struct Derived : Base {};
Base::~Base() = default;
bool IsDerived(Base* b) { return dynamic_cast<Derived*>(b) != nullptr; }
