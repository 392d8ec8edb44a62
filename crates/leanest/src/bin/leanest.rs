fn main() {
    println!("leanest");
}
