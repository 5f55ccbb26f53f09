"""Built-in affordance skills; importing this package registers them."""
