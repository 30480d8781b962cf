from motorsel.cli import main

main()
