"""`separate --teams` (thesis 6.6): many red and blue objects, several cable-robot teams, each
sequentially enclosing objects of one colour and pulling them into its basket of that colour."""
